"""The phase plane: trajectories of two signals from several initial states, with the equilibrium marked."""

from __future__ import annotations

from collections.abc import Mapping
from os import PathLike

import numpy as np

from ._figure import figure, image_format, save

__all__ = ["phase_plot"]


def phase_plot(phase: Mapping, path: str | PathLike, *, title: str | None = None):
    """Each trajectory of ``phase`` as y against x, its start dotted, the equilibrium a black cross.

    Parameters
    ----------
    phase : the ``"phase"`` object of ``netc tran --phase``'s JSON: ``"x"`` and
        ``"y"`` (the signals), ``"equilibrium"`` (signal -> value at the
        operating point), ``"trajectories"`` (each with ``"ic"``,
        ``"outputs"`` and optionally ``"linearized"``, drawn dashed in the
        trajectory's colour)
    path : the image file; ``.png`` or ``.svg``
    title : the figure's title

    The frame holds the circuit's trajectories and the equilibrium; a
    linearized one that runs away leaves it.

    Returns
    -------
    matplotlib.figure.Figure
        One axis: a labelled line per trajectory (its initial state), a
        dashed one per linearized trajectory, a marker at each start and a
        cross labelled ``equilibrium`` at the operating point.

    Raises
    ------
    ValueError
        For an extension other than .png and .svg.
    """
    fmt = image_format(path)
    fig, (ax,) = figure(1)
    x, y = phase["x"], phase["y"]
    seen = [([phase["equilibrium"][x]], [phase["equilibrium"][y]])]
    for trajectory in phase["trajectories"]:
        xs, ys = (np.asarray(trajectory["outputs"][s], dtype=float) for s in (x, y))
        start = " ".join(f"v({node})={volts:g}" for node, volts in trajectory["ic"].items()) or "the deck's start"
        (line,) = ax.plot(xs, ys, label=start)
        seen.append((xs, ys))
        ax.plot(xs[:1], ys[:1], "o", color=line.get_color())
        if "linearized" in trajectory:
            lx, ly = (np.asarray(trajectory["linearized"][s], dtype=float) for s in (x, y))
            ax.plot(lx, ly, linestyle="--", color=line.get_color(), label=f"{start} linearized")
    ax.plot([phase["equilibrium"][x]], [phase["equilibrium"][y]], "kx", markersize=10, mew=2, label="equilibrium")
    _frame(ax, seen)
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    ax.legend(loc="best")
    return save(fig, path, fmt, title)


def _frame(ax, seen) -> None:
    """Limits around the circuit's own trajectories and the equilibrium: a linearization that runs away
    (about a saddle) leaves the frame instead of squeezing the picture to a point."""
    for axis, k in ((ax.set_xlim, 0), (ax.set_ylim, 1)):
        values = np.concatenate([np.asarray(pair[k], dtype=float) for pair in seen])
        values = values[np.isfinite(values)]
        low, high = float(values.min()), float(values.max())
        margin = 0.08 * (high - low) or 0.1 * max(abs(low), 1.0)
        axis(low - margin, high + margin)
