"""What every plot shares: the image format from the file name, a figure on the Agg canvas, units and saving."""

from __future__ import annotations

from os import PathLike, fspath

import numpy as np

__all__ = ["IMAGE_FORMATS", "image_format", "figure", "save", "time_unit", "_unit", "equal_axes"]

#: file extension -> matplotlib format
IMAGE_FORMATS = {".png": "png", ".svg": "svg"}

#: time units, largest first: (seconds per unit, name)
_TIME_UNITS = ((1.0, "s"), (1e-3, "ms"), (1e-6, "µs"), (1e-9, "ns"), (1e-12, "ps"))


def image_format(path: str | PathLike) -> str:
    """The format for ``path``'s extension; ValueError for any other than .png and .svg."""
    name = fspath(path)
    extension = name[name.rfind(".") :].lower() if "." in name else ""
    if extension not in IMAGE_FORMATS:
        raise ValueError(f"cannot plot to {name!r}: the file name must end in .png or .svg")
    return IMAGE_FORMATS[extension]


def figure(rows: int, *, sharex: bool = True):
    """A figure of ``rows`` axes stacked, on the Agg canvas, with light grids."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8.0, 3.0 + 2.5 * rows), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(rows, 1, sharex=sharex, squeeze=False)[:, 0]
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
    return fig, axes


def save(fig, path, fmt: str, title: str | None):
    if title:
        fig.suptitle(title)
    fig.savefig(fspath(path), format=fmt, dpi=120)
    return fig


def _unit(signals) -> str:
    """``voltage [V]``, ``current [A]``, or both for a mix of v(...) and i(...) signals."""
    kinds = {str(s)[:1].lower() for s in signals}
    if kinds == {"v"}:
        return "voltage [V]"
    if kinds == {"i"}:
        return "current [A]"
    return "value [V or A]"


def time_unit(time) -> tuple[float, str]:
    """(seconds per unit, unit) that shows ``time`` [s] with its largest value between 1 and 1000 units.

    >>> time_unit([0.0, 5e-3]), time_unit([0.0, 2.0]), time_unit([0.0, 3e-7]), time_unit([0.0])
    ((0.001, 'ms'), (1.0, 's'), (1e-09, 'ns'), (1.0, 's'))
    """
    largest = float(np.max(np.abs(np.asarray(time, dtype=float)), initial=0.0))
    if largest == 0 or largest >= 1.0:
        return _TIME_UNITS[0]
    return next(((scale, name) for scale, name in _TIME_UNITS if largest >= scale * (1 - 1e-9)), _TIME_UNITS[-1])


def equal_axes(ax, xs, ys) -> None:
    """Equal scales on both axes, limits that keep every point (and its marker) inside with a margin."""
    xs, ys = np.asarray(xs, dtype=float), np.asarray(ys, dtype=float)
    xs, ys = xs[np.isfinite(xs)], ys[np.isfinite(ys)]
    span = max(float(np.ptp(xs)) if xs.size else 0.0, float(np.ptp(ys)) if ys.size else 0.0)
    size = 0.6 * max(span, 0.2 * float(np.abs(np.concatenate([xs, ys])).max(initial=0.0))) or 1.0
    cx = 0.5 * (xs.min() + xs.max()) if xs.size else 0.0
    cy = 0.5 * (ys.min() + ys.max()) if ys.size else 0.0
    ax.set_xlim(cx - size, cx + size)
    ax.set_ylim(cy - size, cy + size)
    ax.set_aspect("equal", adjustable="box")
