"""Running student code in a bubblewrap sandbox with resource limits.

Everything a student writes runs in one of two kinds of processes: the notebook kernel that
nbgrader drives (:class:`ddglib.course.kernel.SandboxedKernelManager`) and the worker of the
integrity regrade (:mod:`ddglib.course.regrade`). Both start through :meth:`Sandbox.command`.

On Linux with `bubblewrap <https://github.com/containers/bubblewrap>`_ (``bwrap``) the process
sees a file system made of read-only binds of the operating system (``/usr``, a few files of
``/etc``), the Python installation and its packages, and ``ddglib``; the only writable places are
its own working folder (the *box*) and a private ``/tmp``. The course (``solutions/``, hidden
tests, ``gradebook.db``), the output folder and every other student's work are not mounted at
all. It has its own network namespace (no network, not even the grader's loopback), its own
process namespace, and it is killed when the process that started it dies. Limits set with
``setrlimit`` bound its CPU time, memory (data segment), processes and file sizes, so a memory
bomb ends in a ``MemoryError`` and a fork bomb in a failed ``fork`` for that student only.

Run as root (a CI machine, a container), bubblewrap runs privileged and the launcher drops to an
unprivileged user id of its own (``SANDBOX_UID_BASE`` + the owner's process id) before the
student's code starts: Linux does not apply the process limit to root, and that id owns nothing
outside the box. Run as an ordinary user, bubblewrap uses a user namespace instead.

Where bubblewrap is missing or cannot run (macOS, Windows, a container without user namespaces,
``DDG_SANDBOX=off``), :func:`availability` says why, grading runs the same commands without the
sandbox (the resource limits still apply), and :func:`announce` prints one warning.
"""

from __future__ import annotations

import contextlib
import functools
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
from dataclasses import asdict, dataclass, field
from pathlib import Path

__all__ = [
    "Limits",
    "Availability",
    "Sandbox",
    "availability",
    "announce",
    "runtime_binds",
    "kill_strays",
    "main_pid",
    "StrayWatch",
    "sandbox_uid",
    "SANDBOX_UID_BASE",
    "DISABLE_ENV",
]

#: Student code run by root gets the user id ``SANDBOX_UID_BASE + pid`` (pid of the process that
#: owns the sandbox, so two sandboxes running at once never share an id).
SANDBOX_UID_BASE = 2_000_000_000
#: ``DDG_SANDBOX=off`` turns the sandbox off (grading still works and says it is not sandboxed).
DISABLE_ENV = "DDG_SANDBOX"

_MiB = 1024**2
_GiB = 1024**3

# Environment variables handed through to student code when the grader has them set.
_PASSTHROUGH_ENV = (
    "LANG",
    "LC_ALL",
    "TZ",
    "MPLBACKEND",
    "PYVISTA_OFF_SCREEN",
    "PYVISTA_JUPYTER_BACKEND",
    "VTK_DEFAULT_OPENGL_WINDOW",
    "NBGRADER_EXECUTION",
    "DDG_GRADING_TIME_LIMIT",
    "PYDEVD_DISABLE_FILE_VALIDATION",
)

# Files and folders of /etc a Python process may need (the dynamic linker, time zone, names).
_ETC = (
    "ld.so.cache",
    "ld.so.conf",
    "ld.so.conf.d",
    "localtime",
    "passwd",
    "group",
    "nsswitch.conf",
    "alternatives",
    "fonts",
    "mime.types",
)


@dataclass(frozen=True)
class Limits:
    """Resource limits of one sandboxed process (``None``: no limit).

    ``memory_bytes`` limits the data segment (``RLIMIT_DATA``: heap and private writable
    mappings, which is what numpy allocates), not the address space, so that thread stacks and
    shared libraries do not count. ``processes`` counts threads too (a kernel uses about ten).
    ``tmp_bytes`` and ``box_bytes`` size the sandbox's ``/tmp`` and its working folder, both
    memory file systems (tmpfs) with bubblewrap. Where control groups can be used
    (:mod:`.cgroups`), the whole sandbox, every process and both file systems together, is
    held to :meth:`group_memory_bytes` and ``processes``.
    """

    cpu_seconds: int | None = 900
    memory_bytes: int | None = 2 * _GiB
    processes: int | None = 96
    file_bytes: int | None = 256 * _MiB
    open_files: int | None = 1024
    tmp_bytes: int | None = 256 * _MiB
    box_bytes: int | None = 256 * _MiB

    def group_memory_bytes(self) -> int | None:
        """What the sandbox's control group may hold: its processes and its two tmpfs."""
        if self.memory_bytes is None:
            return None
        return int(self.memory_bytes) + int(self.tmp_bytes or 0) + int(self.box_bytes or 0)

    def rlimits(self) -> dict[str, int]:
        out = {"RLIMIT_CORE": 0}
        for name, value in (
            ("RLIMIT_CPU", self.cpu_seconds),
            ("RLIMIT_DATA", self.memory_bytes),
            ("RLIMIT_NPROC", self.processes),
            ("RLIMIT_FSIZE", self.file_bytes),
            ("RLIMIT_NOFILE", self.open_files),
        ):
            if value is not None:
                out[name] = int(value)
        return out

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict | None) -> Limits:
        return cls(**(d or {}))


#: The most the sandbox may keep in its folder on the host's disk (the kernel's connection file
#: and sockets): past it the sandbox is killed. Its working folder and /tmp are tmpfs instead.
COMM_BYTES = 1 * _MiB
#: The most of a sandboxed process's own stdout and stderr kept on the host's disk.
OUTPUT_BYTES = 1 * _MiB


@dataclass(frozen=True)
class Availability:
    """Whether student code can be sandboxed here, and why not."""

    sandboxed: bool
    reason: str
    bwrap: str | None = None

    def describe(self) -> str:
        if self.sandboxed:
            return f"student code runs sandboxed ({self.reason})"
        return (
            f"student code is NOT sandboxed: {self.reason}. It runs with the grader's rights: it "
            "can read the hidden tests and the gradebook, write files and use the network. "
            "Resource limits and the integrity regrade still apply"
        )


def short_folder(prefix: str) -> Path:
    """A new folder with a short path (Unix socket paths are limited to about 100 bytes).

    Its name holds this process's id; folders left by a process that is gone (a grading run
    killed with ``kill -9``) are removed on the way."""
    base = Path("/tmp") if os.access("/tmp", os.W_OK) else Path(tempfile.gettempdir())
    for old in base.glob(f"{prefix}*-*"):
        pid = old.name[len(prefix) :].split("-", 1)[0]
        if pid.isdigit() and not _alive(int(pid)):
            shutil.rmtree(old, ignore_errors=True)
    return Path(tempfile.mkdtemp(prefix=f"{prefix}{os.getpid()}-", dir=str(base)))


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def sandbox_uid() -> int | None:
    """The user id student code gets when the grader is root (None otherwise)."""
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        return SANDBOX_UID_BASE + os.getpid()
    return None


# ---------------------------------------------------------------------------------------------
# what the sandbox mounts
# ---------------------------------------------------------------------------------------------


@functools.lru_cache(maxsize=4)
def _fresh_sys_path(python: str) -> tuple[str, ...]:
    """``sys.path`` of a fresh interpreter (no PYTHONPATH, no working directory)."""
    out = subprocess.run(
        [python, "-I", "-c", "import json, sys; print(json.dumps(sys.path))"],
        capture_output=True,
        text=True,
        timeout=60,
        env={"PATH": os.environ.get("PATH", "/usr/bin:/bin")},
    )
    if out.returncode != 0:
        return tuple(p for p in sys.path if p)
    return tuple(p for p in json.loads(out.stdout) if p)


def _ddglib_dir() -> Path:
    import ddglib

    return Path(ddglib.__file__).resolve().parent


def _is_relative_to(path: Path, other: Path) -> bool:
    try:
        path.relative_to(other)
        return True
    except ValueError:
        return False


def runtime_binds(python: str | None = None, exclude: list[Path] | None = None) -> list[str]:
    """The read-only paths a Python process needs: the installation, its packages, ddglib.

    ``exclude`` (e.g. the course folder) is never mounted, nor any folder that contains it: a
    ``sys.path`` entry pointing at a repository root is skipped (``ddglib`` itself is mounted on
    its own, without the rest of the repository).
    """
    python = python or sys.executable
    exclude = [Path(p).resolve() for p in (exclude or [])]
    ddg = _ddglib_dir()
    if ddg.parent.name not in ("site-packages", "dist-packages"):
        exclude.append(ddg.parent)  # a repository root: only its ddglib folder is mounted
    candidates = [
        sys.prefix,
        sys.base_prefix,
        sys.exec_prefix,
        sys.base_exec_prefix,
        str(Path(python).parent.parent),
        str(Path(os.path.realpath(python)).parent.parent),
        *_fresh_sys_path(python),
    ]
    out: list[str] = []
    for c in candidates:
        p = Path(c)
        if not p.exists():
            continue
        for variant in {str(p), os.path.realpath(p)}:
            vp = Path(variant)
            if any(vp == e or _is_relative_to(e, vp) for e in exclude):
                continue
            if variant in ("/", "/usr") or variant.startswith("/usr/"):
                continue  # /usr is mounted whole
            if variant not in out:
                out.append(variant)
    # nested paths are covered by their parents
    out = [p for p in out if not any(q != p and _is_relative_to(Path(p), Path(q)) for q in out)]
    return sorted(out)


@dataclass
class Sandbox:
    """One sandboxed process: its writable box, what else it sees, its environment and limits.

    ``overlays`` are ``(source, target)`` read-only binds placed after the runtime (the regrade
    mounts a copy of ddglib without the reference solutions over the real one this way);
    ``hide`` lists paths covered by an empty folder (e.g. libigl).
    """

    box: Path
    limits: Limits = field(default_factory=Limits)
    env: dict[str, str] = field(default_factory=dict)
    exclude: list[Path] = field(default_factory=list)
    overlays: list[tuple[str, str]] = field(default_factory=list)
    hide: list[str] = field(default_factory=list)
    extra_readonly: list[str] = field(default_factory=list)
    uid: int | None = None
    use_bwrap: bool = True
    cgroup: object | None = None  # a cgroups.Cgroup once prepared, where the machine allows
    comm_dir: Path | None = None  # the shared folder elsewhere (a short path for sockets)

    @property
    def work(self) -> Path:
        """The working folder of the code inside (a sized tmpfs with bubblewrap)."""
        return Path(self.box) / "work"

    @property
    def comm(self) -> Path:
        """The only folder the sandbox shares with the host (kernel connection file, sockets)."""
        return Path(self.comm_dir) if self.comm_dir is not None else Path(self.box) / "comm"

    def prepare(self) -> Path:
        """Create the box (owned by the sandbox user when the grader is root), and its control
        group where the machine allows one."""
        from . import cgroups

        self.box = Path(self.box).resolve()
        for d in (self.box, self.work, self.comm):
            d.mkdir(parents=True, exist_ok=True)
            if self.uid is not None and self.use_bwrap:
                os.chown(d, self.uid, self.uid)
                os.chmod(d, 0o700)
        if self.cgroup is None:
            self.cgroup = cgroups.create(self.limits.group_memory_bytes(), self.limits.processes)
        return self.box

    def release(self) -> None:
        """Remove the control group (killing anything still in it)."""
        if self.cgroup is not None:
            self.cgroup.remove()
            self.cgroup = None
        if self.comm_dir is not None:
            shutil.rmtree(self.comm_dir, ignore_errors=True)

    def comm_bytes(self) -> int:
        """What the sandbox has put in its shared folder on the host's disk."""
        total = 0
        for root, dirs, files in os.walk(self.comm):
            total += 4096 * len(dirs)
            for name in files:
                with contextlib.suppress(OSError):
                    total += os.lstat(os.path.join(root, name)).st_blocks * 512 + 512
        return total

    def give(self, path: Path) -> None:
        """Hand a file the grader wrote into the box over to the sandbox user."""
        if self.uid is not None and self.use_bwrap:
            os.chown(path, self.uid, self.uid)

    def environment(self) -> dict[str, str]:
        python_bin = str(Path(sys.executable).parent)
        env = {
            "PATH": f"{python_bin}:/usr/local/bin:/usr/bin:/bin",
            "HOME": "/tmp/home",
            "TMPDIR": "/tmp",
            "LANG": "C.UTF-8",
            "PYTHONDONTWRITEBYTECODE": "1",
            "PYTHONUNBUFFERED": "1",
            "MPLCONFIGDIR": "/tmp/matplotlib",
            "IPYTHONDIR": "/tmp/ipython",
            "JUPYTER_RUNTIME_DIR": "/tmp/jupyter-runtime",
            "JUPYTER_CONFIG_DIR": "/tmp/jupyter-config",
            "JUPYTER_DATA_DIR": "/tmp/jupyter-data",
            "JUPYTER_PLATFORM_DIRS": "1",
            "XDG_CACHE_HOME": "/tmp/cache",
            "OMP_NUM_THREADS": "1",
            "OPENBLAS_NUM_THREADS": "1",
            "MKL_NUM_THREADS": "1",
            "NUMEXPR_NUM_THREADS": "1",
        }
        if not self.use_bwrap:  # no private /tmp: keep the scratch folders inside the box
            scratch = str(self.work / ".scratch")
            for k in ("HOME", "TMPDIR", "MPLCONFIGDIR", "IPYTHONDIR", "XDG_CACHE_HOME"):
                env[k] = scratch + env[k].removeprefix("/tmp")
            for k in ("JUPYTER_RUNTIME_DIR", "JUPYTER_CONFIG_DIR", "JUPYTER_DATA_DIR"):
                env[k] = scratch + env[k].removeprefix("/tmp")
        for k in _PASSTHROUGH_ENV:
            if k in os.environ:
                env[k] = os.environ[k]
        env.update(self.env)
        return env

    def _bwrap_args(self, bwrap: str) -> list[str]:
        args = [bwrap, "--die-with-parent", "--unshare-pid", "--unshare-net", "--unshare-ipc"]
        args += ["--unshare-uts", "--unshare-cgroup-try", "--hostname", "sandbox"]
        if not (hasattr(os, "geteuid") and os.geteuid() == 0):
            args += ["--unshare-user", "--disable-userns"]
        # the private /tmp first: what is bound below may live under the host's /tmp (a
        # virtual environment or a checkout there), and a later tmpfs would hide it. Sized: an
        # unsized tmpfs may take half the host's memory.
        args += ["--perms", "1777", *self._size(self.limits.tmp_bytes), "--tmpfs", "/tmp"]
        made: set[str] = {"/", "/tmp"}

        def parents(path: str) -> list[str]:
            # bwrap gives the folders it creates on the way to a mount point the modes of the
            # host's folders (a 0700 /root or temporary folder would lock the sandbox user out)
            out = []
            for parent in reversed(Path(path).parents):
                p = str(parent)
                if p not in made:
                    made.add(p)
                    out += ["--perms", "0755", "--dir", p]
            return out

        def ro(src: str, dst: str | None = None) -> list[str]:
            dst = dst or src
            made.add(dst)
            return [*parents(dst), "--ro-bind", src, dst]

        args += ro("/usr")
        for top in ("/bin", "/sbin", "/lib", "/lib32", "/lib64", "/libx32"):
            if os.path.islink(top):
                args += ["--symlink", os.readlink(top), top]
            elif os.path.isdir(top):
                args += ro(top)
        for name in _ETC:
            p = Path("/etc") / name
            if p.exists():
                args += ro(str(p))
        runtime = runtime_binds(exclude=self.exclude)
        for p in runtime:
            args += ro(p)
        ddg = str(_ddglib_dir())
        if not any(ddg == p or ddg.startswith(p + "/") for p in runtime):
            args += ro(ddg)
        for p in self.extra_readonly:
            args += ro(str(p))
        for src, dst in self.overlays:
            args += ro(str(src), str(dst))
        for p in self.hide:
            args += ["--tmpfs", str(p), "--remount-ro", str(p)]
        args += ["--proc", "/proc", "--dev", "/dev"]
        comm, work = str(self.comm), str(self.work)
        args += [*parents(comm), "--bind", comm, comm]
        args += [*parents(work), *self._size(self.limits.box_bytes), "--tmpfs", work]
        args += ["--chdir", work]
        return args

    @staticmethod
    def _size(n: int | None) -> list[str]:
        return [] if n is None else ["--size", str(int(n))]

    def command(self, argv: list[str]) -> list[str]:
        """The command line that runs ``argv`` in this sandbox (or, without bwrap, limited)."""
        cfg = {
            "rlimits": self.limits.rlimits(),
            "uid": self.uid if self.use_bwrap else None,
            # bwrap's --die-with-parent does this for a sandbox
            "die_with_parent": not self.use_bwrap and sys.platform.startswith("linux"),
            "cwd": str(self.work),
            "env": self.environment(),
            "mkdirs": [str(self.work)]
            + [
                self.environment()[k]
                for k in ("HOME", "TMPDIR", "MPLCONFIGDIR", "IPYTHONDIR", "XDG_CACHE_HOME")
            ],
        }
        launcher = [sys.executable, "-I", "-S", "-c", _LAUNCHER, json.dumps(cfg), "--", *argv]
        if self.use_bwrap:
            bwrap = shutil.which("bwrap")
            if bwrap is None:
                raise RuntimeError("bwrap is not installed")
            launcher = [*self._bwrap_args(bwrap), "--", *launcher]
        if self.cgroup is not None:
            launcher = self.cgroup.wrap(launcher)
        return launcher


# Runs first inside the sandbox (trusted code, before any student code): limits, user, exec.
_LAUNCHER = r"""
import json, os, resource, sys
cfg = json.loads(sys.argv[1])
argv = sys.argv[3:]
if cfg.get("die_with_parent"):
    import ctypes, signal
    ctypes.CDLL(None).prctl(1, int(signal.SIGKILL), 0, 0, 0)  # PR_SET_PDEATHSIG
    if os.getppid() == 1:  # the grader died before the line above
        sys.exit("sandbox: the grading process is gone")
for d in cfg["mkdirs"]:
    os.makedirs(d, exist_ok=True)
uid = cfg.get("uid")
if uid is not None and os.getuid() == 0:
    for d in cfg["mkdirs"]:
        os.chown(d, uid, uid)
for name, value in cfg["rlimits"].items():
    resource.setrlimit(getattr(resource, name), (value, value))
if uid is not None and os.getuid() == 0:
    os.setgroups([])
    os.setgid(uid)
    os.setuid(uid)
    if os.getuid() == 0 or os.geteuid() == 0:
        sys.exit("sandbox: could not drop root")
os.umask(0o077)
os.chdir(cfg["cwd"])
os.execve(argv[0], argv, cfg["env"])
"""


# ---------------------------------------------------------------------------------------------
# is it available?
# ---------------------------------------------------------------------------------------------

_AVAILABILITY: Availability | None = None
_ANNOUNCED = False


def _probe() -> Availability:
    if not sys.platform.startswith("linux"):
        return Availability(False, f"bubblewrap needs Linux (this is {sys.platform})")
    if os.environ.get(DISABLE_ENV, "").lower() in ("0", "off", "no", "false"):
        return Availability(False, f"turned off by {DISABLE_ENV}={os.environ[DISABLE_ENV]}")
    bwrap = shutil.which("bwrap")
    if bwrap is None:
        return Availability(
            False, "bwrap was not found (install the Debian/Ubuntu package `bubblewrap`)"
        )
    with tempfile.TemporaryDirectory(prefix="ddg-sandbox-probe-") as tmp:
        box = Path(tmp) / "box"
        sb = Sandbox(box=box, uid=sandbox_uid(), limits=Limits(cpu_seconds=60))
        sb.prepare()
        probe = (
            "import socket, sys, numpy, ddglib\n"
            "try:\n"
            "    socket.create_connection(('127.0.0.1', 9), timeout=1)\n"
            "except OSError:\n"
            "    pass\n"
            "open('probe.txt', 'w').write('ok')\n"
            "print('sandbox-probe-' + open('probe.txt').read())\n"
        )
        try:
            out = subprocess.run(
                sb.command([sys.executable, "-c", probe]),
                capture_output=True,
                text=True,
                timeout=120,
                stdin=subprocess.DEVNULL,
            )
        except (OSError, subprocess.TimeoutExpired) as err:
            return Availability(False, f"bwrap could not be run: {err}", bwrap)
        finally:
            sb.release()
        if out.returncode != 0 or "sandbox-probe-ok" not in out.stdout:
            tail = (out.stderr or out.stdout or "").strip().splitlines()
            why = tail[-1] if tail else f"exit status {out.returncode}"
            return Availability(False, f"bwrap is installed but fails here: {why}", bwrap)
    version = subprocess.run([bwrap, "--version"], capture_output=True, text=True).stdout.strip()
    mode = "as root, student code as an unprivileged user" if sandbox_uid() else "user namespace"
    return Availability(True, f"{version or 'bubblewrap'}, {mode}", bwrap)


def availability(refresh: bool = False) -> Availability:
    """Whether student code can be sandboxed on this machine (probed once per process)."""
    global _AVAILABILITY
    if _AVAILABILITY is None or refresh:
        _AVAILABILITY = _probe()
    return _AVAILABILITY


def announce(log=print) -> Availability:
    """Probe, and say once per process when student code will not be sandboxed."""
    global _ANNOUNCED
    a = availability()
    if not a.sandboxed and not _ANNOUNCED:
        log(f"WARNING: {a.describe()}.")
        _ANNOUNCED = True
    return a


# ---------------------------------------------------------------------------------------------
# processes left behind
# ---------------------------------------------------------------------------------------------


def _proc_table() -> dict[int, tuple[int, int]]:
    """pid -> (parent pid, start time) for every process this process can see."""
    table = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat", "rb") as fh:
                stat = fh.read().decode("ascii", "replace")
        except OSError:
            continue
        rest = stat[stat.rfind(")") + 2 :].split()
        table[int(entry)] = (int(rest[1]), int(rest[19]))
    return table


def _tree(table: dict[int, tuple[int, int]]) -> dict[int, list[int]]:
    children: dict[int, list[int]] = {}
    for pid, (ppid, _) in table.items():
        children.setdefault(ppid, []).append(pid)
    return children


def _keep_and_strays(root: int, nested: bool, table) -> tuple[set[int], list[int]]:
    """(processes to keep, the others) of the sandbox whose outermost process is ``root``.

    With bubblewrap (``nested``) ``root`` is bwrap, its child the sandbox's init, and the
    init's oldest child the main process; without, ``root`` is the main process itself.
    """
    children = _tree(table)
    if nested:
        inits = children.get(root, [])
        keep = {root, *inits}
        tops = list(inits)
        for init in inits:
            kids = sorted(children.get(init, []), key=lambda p: table[p][1])
            if kids:
                keep.add(kids[0])
    else:
        keep, tops = {root}, [root]
    strays, stack = [], list(tops)
    while stack:
        pid = stack.pop()
        for kid in children.get(pid, []):
            stack.append(kid)
            if kid not in keep:
                strays.append(kid)
    return keep, strays


def main_pid(sandbox_pid: int) -> int | None:
    """The main process of a sandbox (what bwrap runs), given the ``bwrap`` process; or None."""
    if not sys.platform.startswith("linux"):
        return None
    table = _proc_table()
    keep, _ = _keep_and_strays(sandbox_pid, True, table)
    inits = {p for p, (pp, _) in table.items() if pp == sandbox_pid}
    mains = [p for p in keep if p != sandbox_pid and p not in inits]
    return mains[0] if mains else None


def kill_strays(root_pid: int, *, nested: bool = True, more_than: int = 0) -> int:
    """Kill the processes of a sandbox other than its main one, if there are more than
    ``more_than`` of them; return how many were killed.

    ``root_pid`` is the ``bwrap`` process (``nested``) or, without bubblewrap, the main process.
    Whatever student code left running (a fork bomb, a background process) goes.
    """
    if not sys.platform.startswith("linux"):
        return 0
    _, strays = _keep_and_strays(root_pid, nested, _proc_table())
    if len(strays) <= more_than:
        return 0
    for pid in strays:
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.kill(pid, signal.SIGKILL)
    return len(strays)


def _lowest_priority(root_pid: int) -> None:
    """Give every process of the sandbox (and so its future children) nice value 19."""
    table = _proc_table()
    children = _tree(table)
    stack = [root_pid]
    while stack:
        pid = stack.pop()
        with contextlib.suppress(OSError):
            os.setpriority(os.PRIO_PROCESS, pid, 19)
        stack += children.get(pid, [])


class OutputSink:
    """A pipe for a sandboxed process's stdout and stderr that keeps at most ``limit`` bytes
    of it in ``path`` on the host (the rest is read and dropped, so the writer never blocks)."""

    def __init__(self, path: Path, limit: int = OUTPUT_BYTES):
        import threading

        self.read_fd, self.write_fd = os.pipe()
        self.path, self.limit = Path(path), limit
        self._thread = threading.Thread(target=self._run, daemon=True, name="ddg-output-sink")
        self._thread.start()

    def _run(self) -> None:
        kept = 0
        with open(self.path, "ab") as fh:
            while True:
                try:
                    chunk = os.read(self.read_fd, 1 << 16)
                except OSError:
                    break
                if not chunk:
                    break
                if kept < self.limit:
                    piece = chunk[: self.limit - kept]
                    fh.write(piece)
                    fh.flush()
                    kept += len(piece)
                    if kept >= self.limit:
                        fh.write(b"\n[... more output dropped by the grader ...]\n")
        with contextlib.suppress(OSError):
            os.close(self.read_fd)

    def close_writer(self) -> None:
        """Close the grader's copy of the write end (after the process has started)."""
        with contextlib.suppress(OSError):
            os.close(self.write_fd)


class StrayWatch:
    """A thread that keeps a sandbox to at most ``max_strays`` processes besides its main one.

    A fork bomb is stopped within ``interval`` seconds (every extra process is killed, not only
    the newest) and the sandbox drops to the lowest CPU priority, so that it cannot slow down
    the students graded at the same time; a few helper processes (``subprocess.run``, a small
    ``multiprocessing`` pool) are left alone.
    """

    def __init__(
        self,
        root_pid: int,
        *,
        nested: bool = True,
        max_strays: int = 8,
        interval: float = 0.2,
        sandbox: Sandbox | None = None,
        on_kill=None,
    ):
        import threading

        self.root_pid, self.nested = root_pid, nested
        self.max_strays, self.interval = max_strays, interval
        self.sandbox, self.on_kill = sandbox, on_kill
        self.killed = 0
        self.why: str | None = None
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True, name="ddg-stray-watch")

    def start(self) -> StrayWatch:
        if sys.platform.startswith("linux"):
            self._thread.start()
        return self

    def _run(self) -> None:
        while not self._stop.wait(self.interval):
            if not os.path.exists(f"/proc/{self.root_pid}"):
                return
            try:
                n = kill_strays(self.root_pid, nested=self.nested, more_than=self.max_strays)
                if n and not self.killed:
                    _lowest_priority(self.root_pid)
                self.killed += n
                if self.sandbox is not None and self.sandbox.comm_bytes() > COMM_BYTES:
                    self.why = (
                        "the sandbox was stopped: it wrote more than "
                        f"{COMM_BYTES // _MiB} MiB into the folder it shares with the grader"
                    )
                    if self.on_kill is not None:
                        self.on_kill(self.why)
                    with contextlib.suppress(ProcessLookupError, PermissionError):
                        os.kill(self.root_pid, signal.SIGKILL)
                    return
            except Exception:  # a process table read mid-change: try again next time
                continue

    def stop(self) -> None:
        self._stop.set()
