"""Memory and process limits for a whole sandbox, with Linux control groups where allowed.

``setrlimit`` limits each process of a sandbox on its own; a control group limits them all
together, the sandbox's tmpfs files included (the kernel charges a tmpfs page to the group that
wrote it). :func:`support` finds out once per process what this machine allows:

* **cgroup v1** (``/sys/fs/cgroup/memory`` and ``/sys/fs/cgroup/pids`` mounted as separate
  hierarchies, as on older distributions and some containers): a child group in each, when the
  grader may create one there (usually as root);
* **cgroup v2** (``/sys/fs/cgroup/cgroup.controllers`` at the top, most current systems): a child
  of the grader's own group, when that group has been delegated to the grader with the
  ``memory`` and ``pids`` controllers enabled for its children (systemd does this for
  ``systemd-run --user --scope -p Delegate=yes``, and a container runtime may for a container);
* otherwise none: the sandbox keeps its per-process limits, and :func:`support` says why.

A group is made per sandbox (:func:`create`), its process joins it before ``bwrap`` starts (a
``/bin/sh`` line in front of the command: everything the sandbox starts inherits the group), and
:meth:`Cgroup.remove` kills what is left in it and deletes it.
"""

from __future__ import annotations

import contextlib
import functools
import os
import signal
import time
import uuid
from dataclasses import dataclass, field
from pathlib import Path

__all__ = ["Support", "Cgroup", "support", "create", "ROOT"]

ROOT = Path("/sys/fs/cgroup")


@dataclass(frozen=True)
class Support:
    """What this machine allows: ``kind`` is "v1", "v2" or "none"; ``reason`` says why."""

    kind: str
    reason: str
    parents: tuple[str, ...] = ()  # v1: (memory parent, pids parent); v2: (parent,)

    @property
    def available(self) -> bool:
        return self.kind != "none"


def _can_make_child(parent: Path) -> bool:
    probe = parent / f"ddg-probe-{os.getpid()}-{uuid.uuid4().hex[:6]}"
    try:
        probe.mkdir()
    except OSError:
        return False
    with contextlib.suppress(OSError):
        probe.rmdir()
    return True


def _own_v2_group(root: Path) -> Path | None:
    try:
        lines = Path("/proc/self/cgroup").read_text().splitlines()
    except OSError:
        return None
    for line in lines:
        if line.startswith("0::"):
            return root / line[3:].lstrip("/")
    return None


def detect(root: Path = ROOT) -> Support:
    """Probe ``root`` (``/sys/fs/cgroup``) for a place to make limited groups in."""
    import sys

    if not sys.platform.startswith("linux"):
        return Support("none", f"control groups need Linux (this is {sys.platform})")
    root = Path(root)
    if (root / "cgroup.controllers").is_file():  # the unified (v2) hierarchy at the top
        own = _own_v2_group(root)
        if own is None or not own.is_dir():
            return Support("none", "cgroup v2, but this process's own group was not found")
        enabled = set()
        with contextlib.suppress(OSError):
            enabled = set((own / "cgroup.subtree_control").read_text().split())
        if not {"memory", "pids"} <= enabled or not _can_make_child(own):
            return Support(
                "none",
                f"cgroup v2, but the group {own} is not delegated to the grader with the memory "
                "and pids controllers (run the grader under `systemd-run --user --scope -p "
                "Delegate=yes`, or in a container with a delegated cgroup)",
            )
        return Support("v2", f"cgroup v2 under {own}", (str(own),))
    memory, pids = root / "memory", root / "pids"
    if (memory / "memory.limit_in_bytes").is_file() and (pids / "cgroup.procs").is_file():
        if _can_make_child(memory) and _can_make_child(pids):
            return Support("v1", "cgroup v1 (memory, pids)", (str(memory), str(pids)))
        return Support("none", "cgroup v1, but the grader may not create groups there (not root?)")
    return Support("none", "no cgroup memory and pids controllers are mounted")


@functools.lru_cache(maxsize=1)
def support() -> Support:
    """:func:`detect` on this machine, once per process."""
    return detect()


@dataclass
class Cgroup:
    """One sandbox's control group(s)."""

    kind: str
    dirs: list[Path] = field(default_factory=list)

    @property
    def procs_files(self) -> list[str]:
        return [str(d / "cgroup.procs") for d in self.dirs]

    def wrap(self, argv: list[str]) -> list[str]:
        """``argv`` started from inside the group (a shell joins it, then execs ``argv``)."""
        n = len(self.dirs)
        joins = " && ".join(f'echo $$ > "${i + 1}"' for i in range(n))
        return ["/bin/sh", "-c", f'{joins} && shift {n} && exec "$@"', "sh"] + [
            *self.procs_files,
            *argv,
        ]

    def pids(self) -> list[int]:
        out = set()
        for f in self.procs_files:
            with contextlib.suppress(OSError, ValueError):
                out |= {int(x) for x in Path(f).read_text().split()}
        return sorted(out)

    def memory_peak(self) -> int | None:
        """The most memory the group has used, in bytes (None where the kernel does not say)."""
        for d in self.dirs:
            for name in ("memory.max_usage_in_bytes", "memory.peak"):
                with contextlib.suppress(OSError, ValueError):
                    return int((d / name).read_text())
        return None

    def oom_killed(self) -> bool:
        """Whether the group's memory limit made the kernel kill one of its processes."""
        for d in self.dirs:
            for name, key in (("memory.oom_control", "oom_kill"), ("memory.events", "oom_kill")):
                with contextlib.suppress(OSError, ValueError):
                    for line in (d / name).read_text().splitlines():
                        k, _, v = line.partition(" ")
                        if k == key and int(v) > 0:
                            return True
        return False

    def remove(self) -> None:
        """Kill whatever is left in the group, then delete it."""
        for _ in range(20):
            pids = self.pids()
            if not pids:
                break
            for pid in pids:
                with contextlib.suppress(ProcessLookupError, PermissionError):
                    os.kill(pid, signal.SIGKILL)
            time.sleep(0.05)
        for d in self.dirs:
            for _ in range(20):
                try:
                    d.rmdir()
                    break
                except FileNotFoundError:
                    break
                except OSError:
                    time.sleep(0.05)


@functools.lru_cache(maxsize=1)
def _remove_stale(sup: Support) -> None:
    """Delete the empty groups of grading processes that are gone (killed with ``kill -9``)."""
    for parent in sup.parents:
        for d in Path(parent).glob("ddg-sandbox-*-*"):
            pid = d.name.split("-")[2]
            if not pid.isdigit():
                continue
            try:
                os.kill(int(pid), 0)
            except ProcessLookupError:
                with contextlib.suppress(OSError):
                    d.rmdir()
            except PermissionError:
                pass


def create(memory_bytes: int | None, processes: int | None, sup: Support | None = None):
    """A new group limited to ``memory_bytes`` (all its processes and tmpfs files together) and
    ``processes``; None where this machine has no usable control groups."""
    sup = sup or support()
    if not sup.available or (memory_bytes is None and processes is None):
        return None
    _remove_stale(sup)
    name = f"ddg-sandbox-{os.getpid()}-{uuid.uuid4().hex[:8]}"
    dirs: list[Path] = []
    try:
        if sup.kind == "v1":
            mem, pids = (Path(p) / name for p in sup.parents)
            mem.mkdir()
            dirs.append(mem)
            pids.mkdir()
            dirs.append(pids)
            if memory_bytes is not None:
                (mem / "memory.limit_in_bytes").write_text(str(int(memory_bytes)))
                memsw = mem / "memory.memsw.limit_in_bytes"
                if memsw.exists():  # no swapping out either
                    with contextlib.suppress(OSError):
                        memsw.write_text(str(int(memory_bytes)))
            if processes is not None:
                (pids / "pids.max").write_text(str(int(processes)))
        else:
            d = Path(sup.parents[0]) / name
            d.mkdir()
            dirs.append(d)
            if memory_bytes is not None:
                (d / "memory.max").write_text(str(int(memory_bytes)))
                with contextlib.suppress(OSError):
                    (d / "memory.swap.max").write_text("0")
            if processes is not None:
                (d / "pids.max").write_text(str(int(processes)))
    except OSError:
        Cgroup(sup.kind, dirs).remove()
        return None
    return Cgroup(sup.kind, dirs)
