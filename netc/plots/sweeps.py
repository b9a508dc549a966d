"""Plots of sweeps: outputs against a swept value, one trace per signal (and per step), to PNG or SVG."""

from __future__ import annotations

from collections.abc import Mapping
from os import PathLike

import numpy as np

from ._figure import _unit, figure, image_format, save

__all__ = ["sweep_plot"]


def sweep_plot(x, responses: Mapping[str, np.ndarray], path: str | PathLike, xlabel: str, *, title: str | None = None):
    """Real responses against a swept value ``x``, one trace per signal; a 2-D response is one trace per row.

    Returns the ``matplotlib.figure.Figure`` (see ``netc.plots``); ValueError for an extension other than .png and .svg.
    """
    fmt = image_format(path)
    fig, (ax,) = figure(1)
    for signal, values in responses.items():
        values = np.atleast_2d(np.asarray(values, dtype=float))
        for k, row in enumerate(values):
            ax.plot(np.asarray(x, dtype=float), row, label=signal if len(values) == 1 else f"{signal} #{k + 1}")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(_unit(responses))
    ax.legend(loc="best")
    return save(fig, path, fmt, title)
