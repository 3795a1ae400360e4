"""What a wrong result most likely is: the sentences :mod:`ddglib.course.grading` adds to a verdict.

A wrong array is often the right one with a simple mistake on top: a constant factor (often a
recognizable one, ``2/π²``), a flipped sign, a constant offset (``π``: a boundary term), an
off-by-one shift, the reverse order, swapped columns, the transpose, a map that is the mirror
image or a rotation of the expected one, or the right values in another order (a vertex
numbering). Each function here tests one such explanation exactly (to a relative ``1e-6``) and
returns the sentence that names it, or ``""``; :func:`diagnose` tries them in that order and
returns the first that fits.

>>> diagnose(np.array([0.5, 1.0, 1.5]) + np.pi, np.array([0.5, 1.0, 1.5]))
' Every value is off by the same amount, 3.14159 = π (an angle off by π: a boundary term?).'
"""

from __future__ import annotations

import itertools
from fractions import Fraction

import numpy as np

__all__ = [
    "name_constant",
    "diagnose",
    "factor_hint",
    "offset_hint",
    "order_hint",
    "motion_hint",
    "permutation_hint",
]

_REL = 1e-6  # how exactly a simple explanation must fit


def _constants() -> list[tuple[float, str]]:
    """Simple numbers a factor or an offset may be: p/q, p/q π^k, p/q √2, p/q √3."""
    out = []
    ratios = sorted({Fraction(p, q) for p in range(1, 9) for q in range(1, 9)})
    bases = [
        (1.0, "", ""),
        (np.pi, "π", "π"),
        (np.pi**2, "π²", "π²"),
        (1 / np.pi, "1/π", "π"),
        (1 / np.pi**2, "1/π²", "π²"),
        (np.sqrt(2), "√2", "√2"),
        (np.sqrt(3), "√3", "√3"),
        (1 / np.sqrt(2), "1/√2", "√2"),
        (1 / np.sqrt(3), "1/√3", "√3"),
    ]
    for r in ratios:
        for value, text, root in bases:
            if text == "":
                name = str(r.numerator) if r.denominator == 1 else f"{r.numerator}/{r.denominator}"
            elif text.startswith("1/"):  # p/(q root)
                den = root if r.denominator == 1 else f"{r.denominator}{root}"
                name = f"{r.numerator}/{den}"
            else:  # p root / q
                num = text if r.numerator == 1 else f"{r.numerator}{text}"
                name = num if r.denominator == 1 else f"{num}/{r.denominator}"
            out.append((float(r) * value, name))
    return out


_CONSTANTS = _constants()


def name_constant(c: float) -> str:
    """The simple expression ``c`` equals (``"2/π²"``, ``"π/2"``, ``"-3"``), or ``""``.

    >>> name_constant(2 / np.pi**2), name_constant(-np.pi / 2), name_constant(0.123)
    ('2/π²', '-π/2', '')
    """
    if not np.isfinite(c) or c == 0:
        return ""
    a = abs(float(c))
    for value, text in _CONSTANTS:
        if abs(a - value) <= _REL * value:
            return ("-" if c < 0 else "") + text
    return ""


def _fits(a: np.ndarray, b: np.ndarray, scale: float) -> bool:
    return a.shape == b.shape and bool(np.all(np.abs(a - b) <= _REL * scale))


def factor_hint(got: np.ndarray, expected: np.ndarray) -> str:
    """Every value is ``c`` times the expected one (``c = -1``: a flipped sign)."""
    e, g = expected.ravel(), got.ravel()
    top = float(np.abs(e).max(initial=0.0))
    mask = np.abs(e) > 1e-12 * max(1.0, top)
    if mask.sum() < 2:
        return ""
    c = float(np.dot(g[mask], e[mask]) / np.dot(e[mask], e[mask]))
    if abs(c) <= 1e-9:  # all zeros: an offset, or an unfinished function, says more
        return ""
    if abs(c - 1) <= 1e-6 or not _fits(g, c * e, max(top, 1e-300)):
        return ""
    if abs(c + 1) < 1e-6:
        return " Every value has the opposite sign of the expected one (a sign convention?)."
    name = name_constant(c)
    if not name:
        return f" Every value is {c:.6g} times the expected one (a missing or extra factor?)."
    inverse = name_constant(1 / c).lstrip("-")
    sign = " and the opposite sign" if c < 0 else ""
    guess = f"a missing factor {inverse}" if abs(c) < 1 else f"an extra factor {name.lstrip('-')}"
    value = f"{c:.6g}" if name == f"{c:.6g}" else f"{c:.6g} = {name}"
    return f" Every value is {value} times the expected one ({guess}{sign}?)."


def _offset_words(d: float) -> str:
    name = name_constant(d)
    text = f"{d:.6g}" + (f" = {name}" if name else "")
    k = d / np.pi
    if name and abs(k - round(k)) < 1e-6 and round(k) != 0:
        text += " (an angle off by a multiple of π: a boundary term?)"
        if abs(abs(k) - 1) < 1e-6:
            text = text.replace("a multiple of π", "π")
    return text


def offset_hint(got: np.ndarray, expected: np.ndarray, bad: np.ndarray) -> str:
    """The wrong entries (or rows) are all off by the same amount."""
    g, e = got.astype(np.float64), expected.astype(np.float64)
    scale = max(1.0, float(np.abs(e).max(initial=0.0)))
    d = g - e
    if g.ndim == 2 and g.shape[1] <= 4 and g.shape[0] >= 2:
        rows = bad.any(axis=1)
        if rows.sum() >= 3 and _fits(d[rows], np.broadcast_to(d[rows][0], d[rows].shape), scale):
            which = "Every row" if rows.all() else f"Each of the {int(rows.sum())} wrong rows"
            return (
                f" {which} is off by the same vector "
                f"({', '.join(f'{x:.6g}' for x in d[rows][0])})"
                " (a translation, or a constant added to each coordinate?)."
            )
    if bad.sum() < 2:
        return ""
    db = d[bad]
    if not _fits(db, np.full(db.shape, db.flat[0]), scale):
        return ""
    if bad.sum() < 3 and not name_constant(float(db.flat[0])):
        return ""  # two equal errors are no evidence of an offset, unless it is a telling one
    which = "Every value is" if bad.all() else f"The {int(bad.sum())} wrong entries are all"
    return f" {which} off by the same amount, {_offset_words(float(db.flat[0]))}."


def _rows(a: np.ndarray) -> np.ndarray:
    return a.reshape(a.shape[0], -1)


def _plural(item: str) -> str:
    return item[:-2] + "ices" if item.endswith("vertex") else item + "s"


def order_hint(got: np.ndarray, expected: np.ndarray, item: str | None = None) -> str:
    """The right values in another order: shifted, reversed, swapped columns, transposed."""
    g, e = got.astype(np.float64), expected.astype(np.float64)
    if g.ndim == 0 or g.shape[0] < 2 or g.shape != e.shape:
        return ""
    scale = max(1.0, float(np.abs(e).max(initial=0.0)))
    things = _plural(item) if item else ("rows" if g.ndim > 1 else "entries")
    one = item or ("row" if g.ndim > 1 else "entry")
    for k in (1, -1, 2, -2):  # got[j] == expected[j + k]
        if g.shape[0] > abs(k) + 1 and _fits(np.roll(g, k, axis=0), e, scale):
            return (
                f" Your {things} are the expected ones shifted by {abs(k)} position"
                f"{'s' if abs(k) > 1 else ''}: your {one} i holds the expected value of {one} "
                f"i {'+' if k > 0 else '-'} {abs(k)} (an off-by-one in np.roll or an index?)."
            )
    if g.shape[0] > 2 and _fits(g[::-1], e, scale):
        return f" Your {things} are the expected ones in reverse order."
    if g.ndim == 2 and 2 <= g.shape[1] <= 4:
        for p in itertools.permutations(range(g.shape[1])):
            if list(p) != sorted(p) and _fits(g[:, list(p)], e, scale):
                moved = [i for i in range(len(p)) if p[i] != i]
                if len(moved) == 2:
                    i, j = moved
                    return (
                        f" Columns {i} and {j} are swapped (your column {i} is the expected {j})."
                    )
                return f" Your columns are the expected ones in the order {list(p)}."
    if g.ndim == 2 and g.shape[0] == g.shape[1] and _fits(g.T, e, scale):
        return " It is the transpose of the expected array (rows and columns exchanged)."
    return ""


def permutation_hint(got: np.ndarray, expected: np.ndarray, item: str | None = None) -> str:
    """The right values (rows) in another order, not a simple shift."""
    g, e = got.astype(np.float64), expected.astype(np.float64)
    if g.ndim == 0 or g.shape != e.shape:
        return ""
    scale = max(1.0, float(np.abs(e).max(initial=0.0)))
    things = _plural(item) if item else ("rows" if g.ndim > 1 else "entries")
    if g.shape[0] > 2:
        r = np.random.default_rng(0).normal(size=_rows(g).shape[1])
        gi, ei = np.argsort(_rows(g) @ r, kind="stable"), np.argsort(_rows(e) @ r, kind="stable")
        if _fits(g[gi], e[ei], scale):
            return (
                f" Your {things} hold the expected values in another order (a permutation: "
                "vertices numbered differently, or values added to the wrong index?)."
            )
    return ""


def motion_hint(got: np.ndarray, expected: np.ndarray) -> str:
    """A map (one point per row) that is the mirror image, or a rotation, of the expected one."""
    g, e = got.astype(np.float64), expected.astype(np.float64)
    if g.ndim != 2 or g.shape != e.shape or g.shape[1] not in (2, 3) or g.shape[0] < 3:
        return ""
    G0, E0 = g - g.mean(axis=0), e - e.mean(axis=0)
    spread = float(np.abs(E0).max(initial=0.0))
    if spread <= 1e-12 or np.linalg.matrix_rank(E0, tol=1e-9 * spread) < g.shape[1]:
        return ""
    U, S, Vt = np.linalg.svd(E0.T @ G0)
    Q = U @ Vt
    s = float(S.sum() / np.sum(E0 * E0))
    if not _fits(G0, s * E0 @ Q, max(spread * max(s, 1.0), 1e-300)):
        return ""
    scaled = "" if abs(s - 1) < 1e-6 else f", scaled by {s:.6g},"
    if np.linalg.det(Q) < 0:
        return (
            f" Your map is mirrored: the mirror image of the expected one (reflected{scaled} "
            "across a line or plane): an orientation mistake, such as a flipped area term or sign?"
        )
    if np.allclose(Q, np.eye(g.shape[1]), atol=1e-6):
        return ""
    if g.shape[1] == 2:
        angle = float(np.degrees(np.arctan2(Q[0, 1], Q[0, 0])))
        return (
            f" Your map is the expected one rotated by {angle:.4g} degrees{scaled.rstrip(',')} "
            "(another starting point or direction?)."
        )
    return f" Your result is the expected one rotated{scaled.rstrip(',')} (a rigid motion)."


def diagnose(
    got: np.ndarray, expected: np.ndarray, bad=None, *, item: str | None = None, factor=True
) -> str:
    """The first of the explanations above that fits exactly, as a sentence, or ``""``.

    ``got`` and ``expected`` are finite float arrays of one shape; ``bad`` marks the entries
    outside the tolerance (all, by default). ``factor=False`` skips the factor and sign test
    (for comparisons already made up to sign).
    """
    got, expected = np.asarray(got, dtype=np.float64), np.asarray(expected, dtype=np.float64)
    if got.shape != expected.shape or got.size < 2:
        return ""
    bad = np.ones(got.shape, dtype=bool) if bad is None else np.asarray(bad, dtype=bool)
    return (
        (factor_hint(got, expected) if factor else "")
        or offset_hint(got, expected, bad)
        or order_hint(got, expected, item)
        or motion_hint(got, expected)
        or permutation_hint(got, expected, item)
    )
