"""Parsing Python on the course side, one thread at a time.

CPython 3.11 keeps the ``ast`` module's recursion counter in the interpreter, not in the call:
two threads parsing at once can fail with a spurious "AST constructor recursion depth mismatch"
(the integrity regrade runs in a thread beside nbgrader). Every parse of the course side goes
through :func:`parse_python`; ``tests/test_architecture.py`` holds it.
"""

from __future__ import annotations

import ast
import threading

__all__ = ["parse_python"]

_PARSE_LOCK = threading.Lock()


def parse_python(source: str) -> ast.Module:
    """``ast.parse(source)``, one thread at a time."""
    with _PARSE_LOCK:
        return ast.parse(source)
