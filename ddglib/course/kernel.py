"""nbgrader's notebook kernel in the sandbox, and a notebook that survives its kernel dying.

:class:`SandboxedKernelManager` starts the kernel through :class:`ddglib.course.sandbox.Sandbox`:
the kernel's working folder is a fresh box (not the autograded folder, whose notebook holds the
hidden tests), the kernel talks to nbgrader over Unix sockets in that box (the sandbox has no
network), and interrupts go to the kernel process alone (a signal to bubblewrap would end the
whole sandbox).

:class:`SandboxedExecute` replaces nbgrader's ``Execute`` preprocessor when ``ddg-course grade``
autogrades a submission (see :func:`course_config_lines`). It uses that kernel manager, and:

* when the kernel dies (``os._exit``, a segmentation fault, a resource limit), it records which
  cell killed it and how, marks the cells after it as not run, and lets nbgrader grade and give
  feedback on the rest, instead of nbgrader dropping the whole submission;
* it cuts outputs longer than ``max_output_chars`` (nbgrader's ``LimitOutput`` counts lines, and a
  megabyte on one line would land whole in the gradebook's notebook and the feedback);
* after every cell it kills the processes the cell left running in the sandbox (a fork bomb, a
  background process), so they cannot go on using the machine while the next cells run.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import tempfile
import weakref
from pathlib import Path

import nbformat
from jupyter_client.manager import AsyncKernelManager
from nbclient.exceptions import CellTimeoutError, DeadKernelError
from nbgrader.preprocessors import Execute
from traitlets import Bool, Dict, Integer, List, Unicode

from . import sandbox as sb

__all__ = [
    "SandboxedKernelManager",
    "SandboxedExecute",
    "stop_all_kernels",
    "describe_exit",
    "course_config_lines",
    "KERNEL_STATUS_FILE",
]

#: Written into the grading course folder by :class:`SandboxedExecute`.
KERNEL_STATUS_FILE = "kernel-status.json"


def describe_exit(returncode: int | None, sandboxed: bool = True, who: str = "the kernel") -> str:
    """Plain words for how a process ended (bubblewrap reports a signal as 128 + n)."""
    if returncode is None:
        return f"{who} stopped responding"
    sig = None
    if returncode < 0:
        sig = -returncode
    elif sandboxed and 128 < returncode < 128 + 65:
        sig = returncode - 128
    if sig is not None:
        name = {
            signal.SIGSEGV: "a segmentation fault (SIGSEGV)",
            signal.SIGKILL: "SIGKILL (a resource limit, or the machine ran out of memory)",
            signal.SIGXCPU: "the CPU time limit (SIGXCPU)",
            signal.SIGXFSZ: "the file size limit (SIGXFSZ)",
            signal.SIGABRT: "an abort (SIGABRT)",
            signal.SIGBUS: "a bus error (SIGBUS)",
            signal.SIGFPE: "a floating-point exception (SIGFPE)",
        }.get(sig)
        if name is None:
            try:
                name = f"signal {signal.Signals(sig).name}"
            except ValueError:
                name = f"signal {sig}"
        return f"{who} was killed by {name}"
    return f"{who} exited with status {returncode} (os._exit or sys.exit?)"


class SandboxedKernelManager(AsyncKernelManager):
    """A kernel manager whose kernel runs in :class:`ddglib.course.sandbox.Sandbox`."""

    box = Unicode(
        "", help="The kernel's working folder (the only writable one); default: a new one"
    ).tag(config=True)
    limits = Dict({}, help="Resource limits (ddglib.course.sandbox.Limits fields)").tag(config=True)
    exclude = List(Unicode(), help="Folders never mounted in the sandbox").tag(config=True)
    use_bwrap = Bool(True, help="Use bubblewrap (False: resource limits only)").tag(config=True)

    _sandbox: sb.Sandbox | None = None

    def _make_sandbox(self) -> sb.Sandbox:
        box = Path(self.box) if self.box else Path(tempfile.mkdtemp(prefix="ddg-kernel-"))
        if box.exists() and any(box.iterdir()):
            box = Path(tempfile.mkdtemp(prefix="kernel-", dir=box))
        sandbox = sb.Sandbox(
            box=box,
            limits=sb.Limits.from_dict(self.limits),
            exclude=[Path(p) for p in self.exclude],
            uid=sb.sandbox_uid(),
            use_bwrap=self.use_bwrap,
            comm_dir=sb.short_folder("ddg-k-"),
        )
        sandbox.prepare()
        return sandbox

    async def _async_pre_start_kernel(self, **kw):
        if self._sandbox is None:
            self._sandbox = self._make_sandbox()
        sandbox = self._sandbox
        if self.use_bwrap:
            # no network in the sandbox: talk over Unix sockets in the folder it shares
            self.transport = "ipc"
            self.ip = str(sandbox.comm / "k")
        self.connection_file = str(sandbox.comm / "kernel.json")
        kw["cwd"] = str(sandbox.work)
        return await super()._async_pre_start_kernel(**kw)

    def format_kernel_cmd(self, extra_arguments=None):
        cmd = super().format_kernel_cmd(extra_arguments)
        assert self._sandbox is not None
        if Path(self.connection_file).exists():
            self._sandbox.give(Path(self.connection_file))
        return self._sandbox.command(cmd)

    _watch: sb.StrayWatch | None = None
    stopped_because: str | None = None

    _output: sb.OutputSink | None = None

    async def _async_launch_kernel(self, kernel_cmd, **kw):
        # The kernel process's own stdout and stderr (ipykernel's start-up banner, a crash
        # report, whatever student code writes to descriptors 1 and 2) go to a file beside the
        # box, not to the grader's terminal; cell output travels over the kernel protocol. At
        # most sandbox.OUTPUT_BYTES of it are kept.
        if self._sandbox is not None:
            box = self._sandbox.box
            self._output = sb.OutputSink(box.parent / f"{box.name}.kernel-output.txt")
            kw.setdefault("stdout", self._output.write_fd)
            kw.setdefault("stderr", self._output.write_fd)
        try:
            await super()._async_launch_kernel(kernel_cmd, **kw)
        finally:
            if self._output is not None:
                self._output.close_writer()
        _LIVE.add(self)
        pid = getattr(self.provisioner, "pid", None)
        if pid is not None:
            if self._watch is not None:
                self._watch.stop()
            self._watch = sb.StrayWatch(
                pid, nested=self.use_bwrap, sandbox=self._sandbox, on_kill=self._stopped
            ).start()

    killed_because: str | None = None

    def _stopped(self, why: str) -> None:
        self.killed_because = why

    async def _async_cleanup_resources(self, restart: bool = False) -> None:
        if self._watch is not None:
            self._watch.stop()
        await super()._async_cleanup_resources(restart)
        if not restart and self._sandbox is not None:
            self._sandbox.release()

    @property
    def sandbox_pid(self) -> int | None:
        """The bubblewrap process, or None."""
        prov = self.provisioner
        if not self.use_bwrap or prov is None or not getattr(prov, "has_process", False):
            return None
        return getattr(prov, "pid", None)

    def kernel_pid(self) -> int | None:
        """The kernel process itself (inside the sandbox), or None."""
        pid = self.sandbox_pid
        if pid is None:
            prov = self.provisioner
            return getattr(prov, "pid", None) if prov is not None else None
        return sb.main_pid(pid)

    async def _async_signal_kernel(self, signum: int) -> None:
        # bubblewrap dies of SIGINT and takes the sandbox with it: signal the kernel alone
        pid = self.kernel_pid() if self.use_bwrap else None
        if pid is not None:
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signum)
            return
        await super()._async_signal_kernel(signum)

    def kill_now(self) -> None:
        """Kill the kernel (with bubblewrap: the whole sandbox) without asking it first."""
        prov = self.provisioner
        proc = getattr(prov, "process", None) if prov is not None else None
        if proc is not None:
            with contextlib.suppress(ProcessLookupError, OSError):
                proc.kill()
            with contextlib.suppress(Exception):
                proc.wait(timeout=5)

    def returncode(self) -> int | None:
        prov = self.provisioner
        proc = getattr(prov, "process", None) if prov is not None else None
        if proc is None:
            return None
        with contextlib.suppress(Exception):
            return proc.poll()
        return None


_LIVE: weakref.WeakSet = weakref.WeakSet()


def stop_all_kernels(reason: str) -> int:
    """Kill every sandboxed kernel this process started (a time limit ran out); return how
    many. The cell running in each ends as if the kernel died, with ``reason`` as the cause."""
    n = 0
    for km in list(_LIVE):
        km.stopped_because = reason
        km.kill_now()
        n += 1
    return n


def _error_output(ename: str, evalue: str):
    return nbformat.v4.new_output(
        "error", ename=ename, evalue=evalue, traceback=[f"{ename}: {evalue}"]
    )


def _cap_text(text: str, limit: int) -> tuple[str, bool]:
    if len(text) <= limit:
        return text, False
    cut = len(text) - limit
    return text[:limit] + f"\n[... {cut} more characters cut by the grader ...]\n", True


def cap_outputs(cell, limit: int) -> int:
    """Cut every output of ``cell`` to about ``limit`` characters; return how many were cut."""
    cut = 0
    for out in cell.get("outputs", []):
        kind = out.get("output_type")
        if kind == "stream":
            text = out.get("text", "")
            text = text if isinstance(text, str) else "".join(text)
            out["text"], was = _cap_text(text, limit)
            cut += was
        elif kind == "error":
            tb = list(out.get("traceback", []))
            joined = "\n".join(tb)
            if len(joined) > limit or len(tb) > 200:
                out["traceback"] = [_cap_text(joined, limit)[0]]
                cut += 1
            out["evalue"], was = _cap_text(str(out.get("evalue", "")), min(limit, 10_000))
            cut += was
        elif kind in ("execute_result", "display_data"):
            data = out.get("data", {})
            for mime in list(data):
                value = data[mime]
                size = len(value) if isinstance(value, str) else len(json.dumps(value))
                if size > limit:
                    if mime == "text/plain":
                        data[mime] = _cap_text(value, limit)[0]
                    else:
                        del data[mime]
                        data.setdefault("text/plain", f"[{mime} output of {size} characters cut]")
                    cut += 1
    return cut


class SandboxedExecute(Execute):
    """nbgrader's ``Execute`` with the sandboxed kernel, crash isolation and output caps."""

    status_file = Unicode("", help="Where to record a kernel's death (JSON)").tag(config=True)
    max_output_chars = Integer(100_000, help="Longest text an output keeps").tag(config=True)
    kill_strays = Bool(True, help="Kill processes a cell leaves behind in the sandbox").tag(
        config=True
    )

    def __init__(self, *args, **kwargs):
        kwargs["kernel_manager_class"] = SandboxedKernelManager
        super().__init__(*args, **kwargs)

    def preprocess(self, nb, resources=None, km=None):
        self._death: dict | None = None
        self._notebook = (resources or {}).get("unique_key") or "notebook"
        try:
            return super().preprocess(nb, resources, km)
        finally:
            if self._death is not None:
                self._record(self._death)

    def _record(self, death: dict) -> None:
        if not self.status_file:
            return
        path = Path(self.status_file)
        data = {}
        if path.exists():
            with contextlib.suppress(ValueError, OSError):
                data = json.loads(path.read_text(encoding="utf-8"))
        data.setdefault("notebooks", {})[self._notebook] = death
        path.write_text(json.dumps(data, indent=1), encoding="utf-8")

    def preprocess_cell(self, cell, resources, index):
        if self._death is not None:
            if cell.cell_type == "code":
                cell.outputs = [
                    _error_output(
                        "KernelDied",
                        "not run: the kernel died in an earlier cell "
                        f"({self._death['description']})",
                    )
                ]
                cell.execution_count = None
                grade_id = cell.get("metadata", {}).get("nbgrader", {}).get("grade_id")
                if grade_id:
                    self._death["not_run"].append(grade_id)
            return cell, self.resources
        try:
            cell, out_resources = super().preprocess_cell(cell, resources, index)
        except (DeadKernelError, CellTimeoutError) as err:
            km = self.km
            hung = isinstance(err, CellTimeoutError)
            if hung and isinstance(km, SandboxedKernelManager):
                km.kill_now()  # it ignores interrupts: stop it, and its processes, for good
            rc = km.returncode() if isinstance(km, SandboxedKernelManager) else None
            use_bwrap = bool(getattr(km, "use_bwrap", False))
            stopped = getattr(km, "stopped_because", None)
            killed = getattr(km, "killed_because", None)
            if stopped:
                description = stopped
            elif killed:
                description = killed
            elif hung:
                description = (
                    "the kernel stopped responding (it went on running after the cell timeout "
                    "and the interrupt)"
                )
            else:
                description = describe_exit(rc, use_bwrap)
            self._death = {
                "cell_index": index,
                "grade_id": cell.get("metadata", {}).get("nbgrader", {}).get("grade_id"),
                "returncode": None if hung else rc,
                "description": description,
                "stopped": bool(stopped),
                "not_run": [],
            }
            self.log.error("The kernel died in cell %s: %s", index, description)
            cell.outputs = list(cell.get("outputs", [])) + [
                _error_output("KernelDied", f"{description} while this cell ran")
            ]
            cap_outputs(cell, self.max_output_chars)
            return cell, self.resources
        if cap_outputs(cell, self.max_output_chars):
            self.log.warning("Cell %s: output cut to %s characters", index, self.max_output_chars)
        if self.kill_strays and isinstance(self.km, SandboxedKernelManager):
            prov = self.km.provisioner
            pid = getattr(prov, "pid", None) if prov is not None else None
            if pid is not None:
                n = sb.kill_strays(pid, nested=self.km.use_bwrap)
                if n:
                    self.log.warning(
                        "Cell %s left %s processes running; they were killed", index, n
                    )
        return cell, out_resources


def course_config_lines(
    box: Path,
    status_file: Path,
    *,
    limits: sb.Limits,
    use_bwrap: bool,
    exclude: list[Path],
    max_output_chars: int = 100_000,
) -> list[str]:
    """Lines for a grading course's nbgrader_config.py that put its kernels in the sandbox."""
    return [
        "",
        "# ---- student code runs sandboxed (written by ddg-course) ----",
        "from nbconvert.preprocessors import ClearMetadataPreprocessor as _ClearMetadata",
        "from nbgrader.preprocessors import (AssignLatePenalties as _Late, "
        "CheckCellMetadata as _CheckMeta,",
        "    IgnorePattern as _Ignore, LimitOutput as _Limit, SaveAutoGrades as _Save)",
        "from ddglib.course.kernel import SandboxedExecute as _SandboxedExecute",
        "c.Autograde.autograde_preprocessors = [_SandboxedExecute, _Ignore, _ClearMetadata, "
        "_Limit, _Save, _Late, _CheckMeta]",
        f"c.SandboxedExecute.status_file = {str(status_file)!r}",
        f"c.SandboxedExecute.max_output_chars = {int(max_output_chars)}",
        f"c.SandboxedKernelManager.box = {str(box)!r}",
        f"c.SandboxedKernelManager.limits = {limits.to_dict()!r}",
        f"c.SandboxedKernelManager.use_bwrap = {bool(use_bwrap)!r}",
        f"c.SandboxedKernelManager.exclude = {[str(p) for p in exclude]!r}",
    ]
