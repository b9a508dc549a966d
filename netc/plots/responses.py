"""Bode plots (with the straight-line asymptotes the course draws) and responses against time."""

from __future__ import annotations

from collections.abc import Mapping
from os import PathLike

import numpy as np

from ._figure import _unit, figure, image_format, save, time_unit

__all__ = ["bode", "time_plot"]


def bode(
    freqs,
    responses: Mapping[str, np.ndarray],
    path: str | PathLike,
    *,
    title: str | None = None,
    asymptotes: Mapping | None = None,
):
    """A Bode plot: magnitude [dB] above phase [deg], against frequency [Hz] on a log axis.

    Parameters
    ----------
    freqs : 1-D array of the frequencies [Hz], all > 0
    responses : signal name -> complex response over ``freqs`` (one trace each)
    path : the image file; ``.png`` or ``.svg``
    title : the figure's title
    asymptotes : signal name -> ``TransferFunction`` whose straight-line asymptotes
        (``netc.compiler.lti.asymptotes``) are drawn dashed beside that signal's trace;
        the phase asymptote is moved by whole turns onto the unwrapped phase

    Returns
    -------
    matplotlib.figure.Figure
        Its two axes each have one labelled line per signal, and one labelled
        ``"SIG asymptote"`` per asymptote. The phase is unwrapped along the
        frequency axis.

    Raises
    ------
    ValueError
        For an extension other than .png and .svg.
    """
    fmt = image_format(path)
    freqs = np.asarray(freqs, dtype=float)
    fig, (magnitude, phase) = figure(2)
    for k, (signal, values) in enumerate(responses.items()):
        color = f"C{k % 10}"
        values = np.asarray(values, dtype=complex)
        with np.errstate(divide="ignore"):
            magnitude.semilogx(freqs, 20.0 * np.log10(np.abs(values)), color=color, label=signal)
        unwrapped = np.degrees(np.unwrap(np.angle(values)))
        phase.semilogx(freqs, unwrapped, color=color, label=signal)
        if asymptotes and signal in asymptotes:
            from netc.compiler.lti.asymptotes import bode_asymptotes

            h = asymptotes[signal]
            lines = _corners(h, freqs)
            level, angle = bode_asymptotes(h, 2.0 * np.pi * lines)
            angle = angle + 360.0 * np.round((unwrapped[0] - angle[0]) / 360.0)
            style = dict(color=color, linestyle="--", linewidth=1.0, label=f"{signal} asymptote")
            magnitude.semilogx(lines, level, **style)
            phase.semilogx(lines, angle, **style)
    magnitude.set_ylabel("magnitude [dB]")
    phase.set_ylabel("phase [deg]")
    phase.set_xlabel("frequency [Hz]")
    magnitude.legend(loc="best")
    return save(fig, path, fmt, title)


def _corners(h, freqs: np.ndarray) -> np.ndarray:
    """The frequencies [Hz] to draw h's asymptotes at: the plot's span, with every corner (and a decade each side)."""
    roots = np.abs(np.concatenate([h.zeros, h.poles]))
    corners = roots[roots > 0] / (2.0 * np.pi)
    points = np.concatenate([np.geomspace(freqs.min(), freqs.max(), 200), corners, corners / 10, corners * 10])
    return np.unique(points[(points >= freqs.min()) & (points <= freqs.max())])


def time_plot(time, responses: Mapping[str, np.ndarray], path: str | PathLike, *, title: str | None = None,
              linearized: Mapping[str, np.ndarray] | None = None):  # fmt: skip
    """Responses against time, voltages and currents on separate axes, time in the unit that suits it.

    Parameters
    ----------
    time : 1-D array of the times [s]
    responses : signal name -> real response over ``time``
    path : the image file; ``.png`` or ``.svg``
    title : the figure's title
    linearized : signal name -> the linearized model's response over ``time``
        (``netc tran --linearized``), drawn dashed in its signal's colour and
        labelled ``SIG linearized``

    Returns
    -------
    matplotlib.figure.Figure
        One axis per kind of signal present (voltages above currents), each
        with one labelled line per signal; the time axis is in s, ms, µs or ns
        (``time_unit``: its largest value between 1 and 1000 units), its
        label saying which.

    Raises
    ------
    ValueError
        For an extension other than .png and .svg.
    """
    fmt = image_format(path)
    groups: dict[str, dict] = {}
    for signal, values in responses.items():
        groups.setdefault("i" if str(signal)[:1].lower() == "i" else "v", {})[signal] = values
    kinds = [kind for kind in ("v", "i") if kind in groups] or ["v"]
    fig, axes = figure(len(kinds))
    scale, unit = time_unit(time)
    shown = np.asarray(time, dtype=float) / scale
    for ax, kind in zip(axes, kinds):
        signals = groups.get(kind, {})
        for signal, values in signals.items():
            (line,) = ax.plot(shown, np.asarray(values, dtype=float), label=signal)
            if linearized is not None and signal in linearized:
                ax.plot(shown, np.asarray(linearized[signal], dtype=float), linestyle="--",
                        color=line.get_color(), label=f"{signal} linearized")  # fmt: skip
        ax.set_ylabel(_unit(signals) if signals else "voltage [V]")
        if signals:
            ax.legend(loc="best")
    axes[-1].set_xlabel(f"time [{unit}]")
    return save(fig, path, fmt, title)
