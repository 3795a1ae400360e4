"""What the views and plots of :mod:`ddglib.viz` share: colours, sizes, colour limits, scalars
per vertex or per face, and new plotters and axes.

Internal: pyvista and matplotlib are imported inside the functions."""

from __future__ import annotations

import numpy as np

from ..validation import DDGInputError, check_choice

WINDOW_SIZE = (700, 500)
DIVERGING = "RdBu_r"
SEQUENTIAL = "viridis"
TITLE_SIZE = 9
BAR_TITLE_GAP = 8  # pixels between a colour bar's title and the bar


def scalars_association(scalars, n: int, m: int, association: str | None, name: str = "scalars"):
    """Return ``(values, "point" | "cell")`` for scalars given per vertex or per face."""
    a = np.asarray(scalars)
    if a.dtype == object or a.ndim != 1:
        raise DDGInputError(
            f"{name} should be a 1D array with one value per vertex (n,) = ({n},) or per face "
            f"(m,) = ({m},); got shape {a.shape}"
        )
    if a.dtype.kind not in "biuf":
        raise DDGInputError(f"{name} should hold real numbers, got dtype {a.dtype}")
    if association is None:
        if a.shape[0] == n:
            association = "point"
        elif a.shape[0] == m:
            association = "cell"
        else:
            raise DDGInputError(
                f"{name} should have one value per vertex (n,) = ({n},) or per face (m,) = ({m},); "
                f"got shape {a.shape}"
            )
    else:
        check_choice(association, "association", ("point", "cell"))
        want = n if association == "point" else m
        if a.shape[0] != want:
            what = "vertex" if association == "point" else "face"
            raise DDGInputError(
                f"{name} with association={association!r} should have one value per {what}, "
                f"shape ({want},); got shape {a.shape}"
            )
    a = a.astype(np.float64)
    if not np.isfinite(a).all():
        raise DDGInputError(f"{name} has {int((~np.isfinite(a)).sum())} NaN or inf entries")
    return a, association


def color_limits(values: np.ndarray, clim, symmetric: bool):
    if clim is not None:
        clim = np.asarray(clim, dtype=np.float64)
        if clim.shape != (2,) or not np.isfinite(clim).all() or not clim[0] < clim[1]:
            raise DDGInputError(f"clim should be (low, high) with low < high, got {clim}")
        return (float(clim[0]), float(clim[1]))
    if symmetric:
        a = float(np.max(np.abs(values))) if values.size else 0.0
        a = a if a > 0 else 1.0
        return (-a, a)
    lo, hi = float(values.min()), float(values.max())
    if hi - lo <= 1e-9 * max(1.0, abs(hi)):  # a constant: centre it in a readable range
        pad = 0.5 * abs(hi) if hi != 0 else 1.0
        lo, hi = lo - pad, hi + pad
    return (lo, hi)


def new_plotter(plotter, off_screen, shape=(1, 1), window_size=None):
    import pyvista as pv

    if plotter is not None:
        return plotter
    kwargs = {"shape": shape}
    if off_screen is not None:
        kwargs["off_screen"] = bool(off_screen)
    if window_size is not None:
        kwargs["window_size"] = list(window_size)
    return pv.Plotter(**kwargs)


def scalar_bar_args(label: str) -> dict:
    return {
        "title": label,
        "vertical": True,
        "position_x": 0.84,
        "position_y": 0.15,
        "width": 0.07,
        "height": 0.7,
        "fmt": "%.3g",
    }


def space_bar_title(pl, label: str) -> None:
    """Lift a vertical colour bar's title off its top label (else "K" over "1" reads "K1")."""
    if label in pl.scalar_bars:
        pl.scalar_bars[label].SetVerticalTitleSeparation(BAR_TITLE_GAP)


def bbox_diagonal(V: np.ndarray) -> float:
    d = float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))
    return d if d > 0 else 1.0


def axes(ax, projection=None):
    import matplotlib.pyplot as plt

    if ax is not None:
        return ax
    if projection is None:
        _, ax = plt.subplots()
    else:
        fig = plt.figure()
        ax = fig.add_subplot(projection=projection)
    return ax
