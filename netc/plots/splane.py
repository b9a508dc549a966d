"""Plots in the s-plane and of loci: the pole-zero map, the Nyquist plot and the root locus."""

from __future__ import annotations

from collections.abc import Sequence
from os import PathLike

import numpy as np

from ._figure import equal_axes, figure, image_format, save

__all__ = ["pole_zero_map", "nyquist", "root_locus"]

_MARKERS = dict(markersize=9, markeredgewidth=2, clip_on=False, linestyle="none")


def _name(function) -> str:
    return f"{function.output}/{function.input}" if function.input else f"{function.symbol}(s)"


def _axes_lines(ax) -> None:
    ax.axhline(0.0, color="0.6", linewidth=0.8)
    ax.axvline(0.0, color="0.6", linewidth=0.8)


def _roots(ax, function, color: str, name: str) -> list[complex]:
    """Poles (x) and zeros (o) of one function, markers never clipped; the points drawn."""
    poles, zeros = np.asarray(function.poles, complex), np.asarray(function.zeros, complex)
    ax.plot(poles.real, poles.imag, "x", color=color, label=f"{name} poles", **_MARKERS)
    if zeros.size:
        ax.plot(zeros.real, zeros.imag, "o", color=color, fillstyle="none", label=f"{name} zeros", **_MARKERS)
    return [*poles, *zeros]


def _s_plane_labels(ax) -> None:
    ax.set_xlabel("real part σ [1/s]")
    ax.set_ylabel("imaginary part ω [rad/s]")


def pole_zero_map(functions: Sequence, path: str | PathLike, *, title: str | None = None):
    """Poles (x) and zeros (o) of transfer functions in the s-plane, one colour per function.

    Parameters
    ----------
    functions : ``compiler.TransferFunction`` objects (their ``poles`` and ``zeros``)
    path : the image file; ``.png`` or ``.svg``
    title : the figure's title

    Returns
    -------
    matplotlib.figure.Figure
        Its axis has, per function, a line of its poles labelled
        ``"OUTPUT/INPUT poles"`` and, when it has zeros, one of its zeros
        labelled ``"OUTPUT/INPUT zeros"``; the real and imaginary axes are
        drawn as unlabelled lines. The axes have equal scales and limits that
        keep every marker inside.

    Raises
    ------
    ValueError
        For an extension other than .png and .svg.
    """
    fmt = image_format(path)
    fig, (ax,) = figure(1)
    _axes_lines(ax)
    points = []
    for k, function in enumerate(functions):
        points += _roots(ax, function, f"C{k % 10}", _name(function))
    points = np.array(points, dtype=complex)
    equal_axes(ax, points.real, points.imag)
    _s_plane_labels(ax)
    ax.legend(loc="best")
    return save(fig, path, fmt, title)


def nyquist(functions: Sequence, path: str | PathLike, *, title: str | None = None):
    """The Nyquist plot of each function: H(jw) for w from 0 to inf (solid) and from -inf to 0 (dashed).

    The frequencies bracket every pole and zero (``frequency_grid``); poles on
    the imaginary axis are passed at a small distance, and the view holds the
    point -1 and the curve up to a few times its typical size (an undamped or
    integrating H runs off to infinity there).

    Returns
    -------
    matplotlib.figure.Figure
        Its axis has, per function, the lines ``"NAME"`` (w >= 0) and
        ``"NAME, w < 0"`` (its mirror image), and the point ``"-1"``.
    """
    from netc.compiler.lti.frequency_metrics import frequency_grid

    fmt = image_format(path)
    fig, (ax,) = figure(1)
    _axes_lines(ax)
    sizes = [1.0]
    for k, function in enumerate(functions):
        color = f"C{k % 10}"
        w = frequency_grid(np.concatenate([function.poles, function.zeros]))
        with np.errstate(divide="ignore", invalid="ignore"):
            values = np.asarray(function(1j * w), dtype=complex)
        values[~np.isfinite(values)] = np.nan
        ax.plot(values.real, values.imag, color=color, label=_name(function))
        ax.plot(
            values.real, -values.imag, color=color, linestyle="--", linewidth=1.0, label=f"{_name(function)}, w < 0"
        )
        finite = np.abs(values[np.isfinite(values)])
        unbounded = np.any(np.abs(np.asarray(function.poles).real) <= 1e-12 * np.abs(function.poles).max(initial=1.0))
        if finite.size:  # the whole curve, or its body when a pole on the axis sends it to infinity
            sizes.append(float(np.quantile(finite, 0.9) if unbounded else finite.max()))
    ax.plot([-1.0], [0.0], "+", color="red", markersize=12, markeredgewidth=2, clip_on=False, label="-1")
    reach = 1.2 * max(sizes)
    ax.set_xlim(-reach, reach)
    ax.set_ylim(-reach, reach)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("real part")
    ax.set_ylabel("imaginary part")
    ax.legend(loc="best")
    return save(fig, path, fmt, title)


def root_locus(functions: Sequence, path: str | PathLike, *, title: str | None = None):
    """The root locus of each function read as a loop gain L: the poles of 1 + k L(s) = 0 for k from 0 up.

    Returns
    -------
    matplotlib.figure.Figure
        Its axis has, per function, one line per branch (the first labelled
        ``"NAME locus"``), its poles (x) and zeros (o) as in ``pole_zero_map``,
        and the closed-loop poles at k = 1 (squares, ``"NAME at k = 1"``).
    """
    from netc.compiler.lti.root_locus import root_locus as locus

    fmt = image_format(path)
    fig, (ax,) = figure(1)
    _axes_lines(ax)
    points = []
    for k, function in enumerate(functions):
        color, name = f"C{k % 10}", _name(function)
        gains, poles = locus(function)
        for branch in range(poles.shape[1]):
            ax.plot(poles[:, branch].real, poles[:, branch].imag, color=color, linewidth=1.2,
                    label=f"{name} locus" if branch == 0 else "_branch")  # fmt: skip
        at_one = poles[int(np.flatnonzero(gains == 1.0)[0])]
        ax.plot(at_one.real, at_one.imag, "s", color=color, fillstyle="none", label=f"{name} at k = 1", **_MARKERS)
        points += _roots(ax, function, color, name) + list(at_one)
    points = np.array(points, dtype=complex)
    equal_axes(ax, points.real, points.imag)
    _s_plane_labels(ax)
    ax.legend(loc="best")
    return save(fig, path, fmt, title)
