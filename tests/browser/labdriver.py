"""Drive JupyterLab in headless Chromium: the server, the page actions, the pixel check.

Used by the fixtures in ``conftest.py``. Playwright is imported only inside the functions that need
it, so this module imports (and pytest's doctest collection passes) without it.

What the helpers rely on in JupyterLab 4 (checked against 4.6):

- the main menu entries carry their command id (``li.lm-Menu-item[data-command=...]``);
- the status bar shows ``<kernel name> | <status>`` for the current notebook;
- a code cell's prompt reads ``[*]:`` while it is queued or running and ``[n]:`` once run;
- error outputs are rendered with ``data-mime-type="application/vnd.jupyter.stderr"``;
- every cell of a notebook stays in the DOM (the default windowing hides off-screen cells with
  ``content-visibility`` but keeps them), so the n-th ``.jp-Cell`` is the notebook's n-th cell;
- nbgrader's Validate button has the class ``validate-button``; its verdict dialog is titled
  "Validation Results" and holds ``#validation-message`` with a class ``validation-success``,
  ``validation-failed``, ``validation-changed`` or ``validation-type-changed``;
- a pyvista trame view is an ``iframe.pyvista`` whose page draws the scene in an ``img``
  (server-side rendering, the default) or a ``canvas`` (client-side, vtk.js in WebGL), under a
  toolbar (a vuetify ``.v-card``) at its top left.
"""

from __future__ import annotations

import io
import json
import os
import re
import secrets
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import numpy as np

# Flags for a headless Chromium with no network of its own and no first-run chores. Chromium falls
# back to SwiftShader (software WebGL) with --disable-gpu; --enable-unsafe-swiftshader keeps that
# fallback allowed in releases that ask for it explicitly. Server-side trame views are plain
# images and need no WebGL at all; client-side (vtk.js) views do.
CHROMIUM_FLAGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--enable-unsafe-swiftshader",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-dev-shm-usage",
]
VIEWPORT = {"width": 1400, "height": 1000}

SERVER_START_TIMEOUT = 90  # seconds for jupyter lab to answer /api/status
NOTEBOOK_TIMEOUT = 180  # seconds for "run all" on one notebook, or for nbgrader's Validate
VIEW_TIMEOUT = 45  # seconds for a 3D view to show a drawn scene

# A 3D view counts as drawn when, below its toolbar, the grey levels vary and enough pixels differ
# from the background. A blank view (background only) has variance 0 and drawn fraction 0; a
# mesh filling a fair part of a 700 x 500 view gives a variance in the thousands.
MIN_VIEW_VARIANCE = 100.0
MIN_VIEW_DRAWN_FRACTION = 0.02


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


# ------------------------------------------------------------------------------------------------
# the server
# ------------------------------------------------------------------------------------------------
class LabServer:
    """``jupyter lab`` on loopback, rooted at ``root``; :meth:`stop` ends its process group.

    The server runs with ``root`` as its working directory, where nbgrader's server extensions
    look for ``nbgrader_config.py``. The pyvista backend is left to the notebooks (the test run's
    ``PYVISTA_JUPYTER_BACKEND=static`` is removed), so they show the interactive trame views a
    student gets. Jupyter's config, JupyterLab's settings and workspaces and the runtime files live
    in ``scratch``: the user's own settings do not leak in, and the test's answers (the news
    question) do not leak out.
    """

    def __init__(self, root: Path, scratch: Path):
        self.root = Path(root)
        self.port = free_port()
        self.token = secrets.token_hex(24)
        self.url = f"http://127.0.0.1:{self.port}"
        self.log_path = Path(scratch) / "jupyter-lab.log"
        self.news_answered = False
        env = dict(os.environ)
        # nbgrader runs `alembic` from the PATH to create a gradebook: put this Python's scripts
        # first, even when its virtual environment is not activated.
        env["PATH"] = os.pathsep.join([str(Path(sys.executable).parent), env.get("PATH", "")])
        env.pop("PYVISTA_JUPYTER_BACKEND", None)
        env.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
        for key, sub in {
            "JUPYTER_CONFIG_DIR": "config",
            "JUPYTERLAB_SETTINGS_DIR": "lab-settings",
            "JUPYTERLAB_WORKSPACES_DIR": "lab-workspaces",
            "JUPYTER_RUNTIME_DIR": "runtime",
        }.items():
            (Path(scratch) / sub).mkdir(parents=True, exist_ok=True)
            env[key] = str(Path(scratch) / sub)
        cmd = [
            sys.executable, "-m", "jupyter", "lab",
            "--no-browser", "--allow-root",
            "--ip=127.0.0.1", f"--port={self.port}", "--port-retries=0",
            f"--ServerApp.token={self.token}",
            f"--ServerApp.root_dir={self.root}",
            # no request to pypi.org for a newer JupyterLab
            "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
        ]  # fmt: skip
        self._log = self.log_path.open("wb")
        self.proc = subprocess.Popen(
            cmd, cwd=self.root, env=env, stdout=self._log, stderr=subprocess.STDOUT,
            start_new_session=True,
        )  # fmt: skip

    def log_tail(self, n: int = 40) -> str:
        try:
            lines = self.log_path.read_text(errors="replace").splitlines()
        except OSError:
            return ""
        return "\n".join(lines[-n:])

    def api(self, path: str, method: str = "GET", timeout: float = 10):
        """Call the server's REST API with the token; return the decoded JSON (None if empty)."""
        req = urllib.request.Request(
            f"{self.url}{path}", method=method, headers={"Authorization": f"token {self.token}"}
        )
        with urllib.request.urlopen(req, timeout=timeout) as resp:
            body = resp.read()
        return json.loads(body) if body else None

    def wait_ready(self, timeout: float = SERVER_START_TIMEOUT) -> float:
        """Wait until ``/api/status`` answers; return the seconds it took."""
        start = time.monotonic()
        while time.monotonic() - start < timeout:
            if self.proc.poll() is not None:
                raise RuntimeError(
                    f"jupyter lab exited with code {self.proc.returncode}:\n{self.log_tail()}"
                )
            try:
                self.api("/api/status", timeout=2)
                return time.monotonic() - start
            except (urllib.error.URLError, ConnectionError, TimeoutError, ValueError):
                time.sleep(0.3)
        raise RuntimeError(f"jupyter lab did not answer within {timeout} s:\n{self.log_tail()}")

    def stop(self) -> None:
        """Terminate the server's process group (its kernels and trame servers too)."""
        if self.proc.poll() is None:
            try:
                os.killpg(self.proc.pid, signal.SIGTERM)
                self.proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait(timeout=5)
            except ProcessLookupError:
                pass
        try:  # anything of the group still alive (a kernel that ignored SIGTERM)
            os.killpg(self.proc.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
        self._log.close()

    def lab_url(self, path: str = "") -> str:
        """URL of ``path`` (or of no document) in JupyterLab, with the token, in a new workspace."""
        where = f"/lab/tree/{path}" if path else "/lab"
        return f"{self.url}{where}?token={self.token}&reset"

    def shutdown_kernels(self) -> None:
        """End every kernel session (between tests, so that they do not add up)."""
        for session in self.api("/api/sessions") or []:
            self.api(f"/api/sessions/{session['id']}", method="DELETE")


# ------------------------------------------------------------------------------------------------
# pixels
# ------------------------------------------------------------------------------------------------
def image_stats(png: bytes, skip_top: int = 0) -> dict:
    """Grey-level variance and the share of drawn pixels of a PNG image.

    ``skip_top`` rows are left out (a toolbar drawn over the view). The background is the most
    common colour; a pixel counts as drawn when one of its channels differs from the background's
    by more than 24 levels.

    Examples
    --------
    >>> from PIL import Image
    >>> buf = io.BytesIO()
    >>> img = np.full((40, 50, 3), 255, np.uint8)
    >>> img[20:30, 10:30] = (30, 60, 200)
    >>> Image.fromarray(img).save(buf, format="PNG")
    >>> s = image_stats(buf.getvalue())
    >>> round(s["drawn_fraction"], 3), s["variance"] > 1000
    (0.1, True)
    >>> image_stats(buf.getvalue(), skip_top=30)["variance"]
    0.0
    """
    from PIL import Image

    rgb = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=np.int16)[skip_top:]
    flat = rgb.reshape(-1, 3)
    colours, counts = np.unique(flat, axis=0, return_counts=True)
    background = colours[np.argmax(counts)]
    drawn = np.abs(flat - background).max(axis=1) > 24
    grey = flat.astype(np.float64) @ np.array([0.299, 0.587, 0.114])
    return {
        "variance": float(grey.var()),
        "drawn_fraction": float(drawn.mean()),
        "colours": int(len(colours)),
        "size": (int(rgb.shape[1]), int(rgb.shape[0])),
        "skipped_rows": int(skip_top),
    }


def view_is_drawn(stats: dict) -> bool:
    return (
        stats["variance"] > MIN_VIEW_VARIANCE and stats["drawn_fraction"] > MIN_VIEW_DRAWN_FRACTION
    )


# ------------------------------------------------------------------------------------------------
# JavaScript run in the page
# ------------------------------------------------------------------------------------------------
# The notebook in the current main-area tab.
NOTEBOOK = ".jp-NotebookPanel:not(.lm-mod-hidden) .jp-Notebook"

# The kernel status of the current notebook, from the status bar.
KERNEL_STATUS_JS = r"""
() => {
  for (const e of document.querySelectorAll('.jp-StatusBar-Item')) {
    const m = e.textContent.match(/\|\s*([A-Z][a-z]+( Kernel)?)\s*$/);  // "Python 3 | Idle"
    if (m) return m[1];
  }
  return 'none';
}
"""

RUNNING_JS = f"""
() => [...document.querySelectorAll('{NOTEBOOK} .jp-CodeCell .jp-InputArea-prompt')]
        .some(e => e.textContent.includes('*'))
"""

# Every queued cell has run: no [*] prompt left, some cell numbered, the kernel idle.
ALL_DONE_JS = f"""
() => {{
  const prompts = [...document.querySelectorAll('{NOTEBOOK} .jp-CodeCell .jp-InputArea-prompt')]
                    .map(e => e.textContent);
  if (!prompts.length || prompts.some(t => t.includes('*'))) return false;
  return prompts.some(t => /\\[\\d+\\]/.test(t)) && ({KERNEL_STATUS_JS})() === 'Idle';
}}
"""

CELLS_JS = f"""
() => [...document.querySelectorAll('{NOTEBOOK} .jp-Cell')].map((c, index) => {{
  const prompt = c.querySelector('.jp-InputArea-prompt');
  const outs = [...c.querySelectorAll('.jp-OutputArea-output')];
  const stderr = outs.filter(
    o => o.getAttribute('data-mime-type') === 'application/vnd.jupyter.stderr');
  return {{
    index,
    type: c.classList.contains('jp-CodeCell') ? 'code'
        : c.classList.contains('jp-MarkdownCell') ? 'markdown' : 'raw',
    prompt: prompt ? prompt.textContent.trim() : '',
    errors: stderr.filter(o => /Traceback|Error|Exception/.test(o.textContent))
                  .map(o => o.textContent.slice(-1200)),
    text: outs.map(o => o.textContent).join('\\n').slice(0, 2000),
    views: c.querySelectorAll('iframe.pyvista').length,
    images: c.querySelectorAll('.jp-OutputArea-output img').length,
  }};
}})
"""

# The text held by the editor of cell i (CodeMirror 6 keeps its view on the content element).
EDITOR_TEXT_JS = f"""
(i) => {{
  const cell = document.querySelectorAll('{NOTEBOOK} .jp-Cell')[i];
  const content = cell.querySelector('.cm-content');
  const view = content && content.cmView && (content.cmView.view || content.cmView.rootView?.view);
  if (view) return view.state.doc.toString();
  return [...cell.querySelectorAll('.cm-line')].map(l => l.textContent).join('\\n');
}}
"""

# Inside a trame view: the bottom edge of its toolbar, and whether a drawn scene is on show.
VIEW_STATE_JS = """
() => {
  const bar = document.querySelector('.v-card');
  const shown = [...document.querySelectorAll('img, canvas')].filter(e => {
    const r = e.getBoundingClientRect();
    return r.width > 50 && r.height > 50 && r.right > 0 && r.bottom > 0;
  });
  return {
    toolbarBottom: bar ? Math.ceil(bar.getBoundingClientRect().bottom) : 0,
    drawables: shown.map(e => e.tagName.toLowerCase()),
  };
}
"""


# ------------------------------------------------------------------------------------------------
# the page
# ------------------------------------------------------------------------------------------------
class JupyterLabPage:
    """One browser page on JupyterLab, and the actions the browser tests need."""

    def __init__(self, page, server: LabServer, shots: Path):
        self.page = page
        self.server = server
        self.shots = Path(shots)
        self.console_errors: list[str] = []
        self._n = 0
        page.on("console", self._on_console)
        page.set_default_timeout(30_000)

    def _on_console(self, message) -> None:
        if message.type == "error":
            self.console_errors.append(message.text)

    # -- screenshots ----------------------------------------------------------------------------
    def shot(self, step: str, locator=None) -> Path:
        """Save a screenshot of the page (or of one element) as ``NN_<step>.png``; return it."""
        self._n += 1
        path = self.shots / f"{self._n:02d}_{step}.png"
        if locator is None:
            self.page.screenshot(path=str(path))
        else:
            locator.screenshot(path=str(path))
        return path

    # -- opening --------------------------------------------------------------------------------
    def open(self, path: str) -> None:
        """Open a notebook (path relative to the server root); wait until its kernel is idle."""
        self.page.goto(self.server.lab_url(path))
        self.page.wait_for_selector(f"{NOTEBOOK} .jp-Cell", timeout=60_000)
        self.dismiss_popups()
        self.wait_kernel_idle(timeout=60)
        self.dismiss_popups()

    def open_lab(self) -> None:
        """Open JupyterLab on the file browser, with no document."""
        self.page.goto(self.server.lab_url(""))
        self.page.wait_for_selector(".jp-DirListing-content", timeout=60_000)
        self.dismiss_popups()

    def kernel_status(self) -> str:
        """The kernel status shown in the status bar ("Idle", "Busy", "Unknown", ...)."""
        return self.page.evaluate(KERNEL_STATUS_JS)

    def wait_kernel_idle(self, timeout: float = 60) -> None:
        self.page.wait_for_function(
            f"() => ({KERNEL_STATUS_JS})() === 'Idle'", timeout=timeout * 1000, polling=250
        )

    def dismiss_popups(self) -> None:
        """Accept a "Select Kernel" dialog and answer "No" to the Jupyter news toast.

        The news question comes a few seconds after the first page loads; the answer is kept in
        the scratch settings, so it is waited for only once per server.
        """
        from playwright.sync_api import Error as PlaywrightError

        page = self.page
        dialog = page.locator(".jp-Dialog", has_text="Select Kernel")
        if dialog.count():
            dialog.locator(".jp-mod-accept").first.click()
            dialog.first.wait_for(state="detached")
        no = page.locator(".jp-toast-button", has_text=re.compile(r"^No$"))
        wait_ms = 1 if self.server.news_answered else 8_000
        try:
            no.first.wait_for(state="visible", timeout=wait_ms)
            no.first.click(timeout=3_000)
            self.server.news_answered = True
        except PlaywrightError:  # no question, or it went away while we clicked
            self.server.news_answered = True

    # -- menus and dialogs ----------------------------------------------------------------------
    def menu(self, menu: str, command: str) -> None:
        """Click a main-menu entry, the item chosen by its JupyterLab command id."""
        self.page.locator(f".lm-MenuBar-itemLabel:text-is('{menu}')").click()
        self.page.locator(f"li.lm-Menu-item[data-command='{command}']").click()

    def accept_dialog(self, title_part: str) -> None:
        dialog = self.page.locator(".jp-Dialog", has_text=title_part)
        dialog.wait_for()
        dialog.locator(".jp-mod-accept").first.click()
        dialog.wait_for(state="detached")

    # -- running --------------------------------------------------------------------------------
    def run_all(self, restart: bool = False, timeout: float = NOTEBOOK_TIMEOUT) -> float:
        """Run every cell (Run > Run All Cells, or Restart Kernel and Run All); return seconds.

        JupyterLab stops at the first cell that raises: the cells after it stay unrun.
        """
        from playwright.sync_api import Error as PlaywrightError

        start = time.monotonic()
        if restart:
            self.menu("Run", "runmenu:restart-and-run-all")
            self.accept_dialog("Restart Kernel")
        else:
            self.menu("Run", "runmenu:run-all")
        try:  # the run has begun once a prompt shows [*]; a short notebook may be done before
            self.page.wait_for_function(RUNNING_JS, timeout=10_000, polling=100)
        except PlaywrightError:
            pass
        self.page.wait_for_function(ALL_DONE_JS, timeout=timeout * 1000, polling=250)
        return time.monotonic() - start

    def cells(self) -> list[dict]:
        """Per cell: index, type, prompt, error tracebacks, output text, number of 3D views."""
        return self.page.evaluate(CELLS_JS)

    def set_cell_source(self, index: int, source: str) -> None:
        """Replace the text of cell ``index`` by typing into its editor (select all, insert text).

        A rendered Markdown cell is opened for editing first (a double click); running the
        notebook renders it again.
        """
        cell = self.page.locator(f"{NOTEBOOK} .jp-Cell").nth(index)
        cell.scroll_into_view_if_needed()
        if "jp-MarkdownCell" in (cell.get_attribute("class") or ""):
            cell.locator(".jp-MarkdownOutput, .jp-RenderedMarkdown").first.dblclick()
        editor = cell.locator(".cm-content")
        editor.click()
        self.page.keyboard.press("Control+a")
        self.page.keyboard.press("Delete")
        # insert_text inserts the way a paste does: no auto-indent or bracket closing per key
        self.page.keyboard.insert_text(source)
        got = self.page.evaluate(EDITOR_TEXT_JS, index)
        self.page.keyboard.press("Escape")  # back to command mode
        if got.strip() != source.strip():
            raise AssertionError(
                f"cell {index} holds other text after typing:\n{got}\n--- expected ---\n{source}"
            )

    # -- 3D views -------------------------------------------------------------------------------
    def views(self):
        """The pyvista trame views (iframes) of the current notebook."""
        return self.page.locator(f"{NOTEBOOK} iframe.pyvista")

    def check_view(self, index: int, step: str, timeout: float = VIEW_TIMEOUT) -> dict:
        """Screenshot 3D view ``index`` until it shows a drawn scene (or time runs out).

        The screenshot of the view's element is saved as ``NN_<step>.png``; the statistics of its
        pixels below the toolbar are returned with ``drawn`` (bool), ``seconds`` and ``path``.
        """
        view = self.views().nth(index)
        view.scroll_into_view_if_needed()
        start = time.monotonic()
        stats: dict = {}
        state: dict = {}
        while True:
            frame = view.element_handle().content_frame()
            state = frame.evaluate(VIEW_STATE_JS) if frame is not None else {}
            png = view.screenshot()
            stats = image_stats(png, skip_top=state.get("toolbarBottom", 0) + 4)
            if (view_is_drawn(stats) and state.get("drawables")) or (
                time.monotonic() - start > timeout
            ):
                break
            time.sleep(1.0)
        self._n += 1
        path = self.shots / f"{self._n:02d}_{step}.png"
        path.write_bytes(png)
        return {
            **stats,
            "drawn": view_is_drawn(stats) and bool(state.get("drawables")),
            "drawables": state.get("drawables", []),
            "seconds": round(time.monotonic() - start, 1),
            "path": path,
        }

    # -- nbgrader -------------------------------------------------------------------------------
    def validate(self, timeout: float = NOTEBOOK_TIMEOUT) -> dict:
        """Click nbgrader's Validate button; return the verdict (``kind``, ``text``, ``seconds``).

        ``kind`` is "success", "failed", "changed" or "type-changed" (from the dialog's message),
        or "error" when the validate command itself failed. The dialog stays open.
        """
        start = time.monotonic()
        self.page.locator(".jp-NotebookPanel:not(.lm-mod-hidden) .validate-button").click()
        dialog = self.page.locator(".jp-Dialog", has_text="Validation Results")
        dialog.wait_for(timeout=timeout * 1000)
        message = dialog.locator("#validation-message")
        classes = (message.get_attribute("class") or "").split()
        kinds = [c.removeprefix("validation-") for c in classes if c.startswith("validation-")]
        return {
            "kind": kinds[0] if kinds else "error",
            "text": message.inner_text(),
            "seconds": round(time.monotonic() - start, 1),
        }

    def close_dialog(self) -> None:
        dialog = self.page.locator(".jp-Dialog")
        dialog.locator(".jp-mod-accept").first.click()
        dialog.wait_for(state="detached")
