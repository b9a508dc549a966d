"""Plots of responses and of poles and zeros, written to PNG or SVG files.

matplotlib is the optional extra ``plot`` (``pip install netc[plot]``). The
figures are built with ``matplotlib.figure.Figure`` and the Agg canvas, not
pyplot: nothing opens a window, no global figure state is kept, and the
functions work without a display. Each function returns the ``Figure`` it
saved, whose axes hold one line per trace (labelled by signal) for tests and
notebooks.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from os import PathLike, fspath

import numpy as np

__all__ = ["bode", "time_plot", "pole_zero_map", "IMAGE_FORMATS"]

#: file extension -> matplotlib format
IMAGE_FORMATS = {".png": "png", ".svg": "svg"}


def _image_format(path: str | PathLike) -> str:
    """The format for ``path``'s extension; ValueError for any other than .png and .svg."""
    name = fspath(path)
    extension = name[name.rfind(".") :].lower() if "." in name else ""
    if extension not in IMAGE_FORMATS:
        raise ValueError(f"cannot plot to {name!r}: the file name must end in .png or .svg")
    return IMAGE_FORMATS[extension]


def _figure(rows: int):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    figure = Figure(figsize=(8.0, 3.0 + 2.5 * rows), layout="constrained")
    FigureCanvasAgg(figure)
    axes = figure.subplots(rows, 1, sharex=True, squeeze=False)[:, 0]
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
    return figure, axes


def _save(figure, path, fmt: str, title: str | None):
    if title:
        figure.suptitle(title)
    figure.savefig(fspath(path), format=fmt, dpi=120)
    return figure


def _unit(signals) -> str:
    """``voltage [V]``, ``current [A]``, or both for a mix of v(...) and i(...) signals."""
    kinds = {str(s)[:1].lower() for s in signals}
    if kinds == {"v"}:
        return "voltage [V]"
    if kinds == {"i"}:
        return "current [A]"
    return "value [V or A]"


def bode(freqs, responses: Mapping[str, np.ndarray], path: str | PathLike, *, title: str | None = None):
    """A Bode plot: magnitude [dB] above phase [deg], against frequency [Hz] on a log axis.

    Parameters
    ----------
    freqs : 1-D array of the frequencies [Hz], all > 0
    responses : signal name -> complex response over ``freqs`` (one trace each)
    path : the image file; ``.png`` or ``.svg``
    title : the figure's title

    Returns
    -------
    matplotlib.figure.Figure
        Its two axes each have one labelled line per signal. The phase is
        unwrapped along the frequency axis.

    Raises
    ------
    ValueError
        For an extension other than .png and .svg.
    """
    fmt = _image_format(path)
    freqs = np.asarray(freqs, dtype=float)
    figure, (magnitude, phase) = _figure(2)
    for signal, values in responses.items():
        values = np.asarray(values, dtype=complex)
        with np.errstate(divide="ignore"):
            magnitude.semilogx(freqs, 20.0 * np.log10(np.abs(values)), label=signal)
        phase.semilogx(freqs, np.degrees(np.unwrap(np.angle(values))), label=signal)
    magnitude.set_ylabel("magnitude [dB]")
    phase.set_ylabel("phase [deg]")
    phase.set_xlabel("frequency [Hz]")
    magnitude.legend(loc="best")
    return _save(figure, path, fmt, title)


def time_plot(time, responses: Mapping[str, np.ndarray], path: str | PathLike, *, title: str | None = None):
    """Responses against time [s], one trace per signal, on one axis.

    Parameters
    ----------
    time : 1-D array of the times [s]
    responses : signal name -> real response over ``time``
    path : the image file; ``.png`` or ``.svg``
    title : the figure's title

    Returns
    -------
    matplotlib.figure.Figure
        Its axis has one labelled line per signal.

    Raises
    ------
    ValueError
        For an extension other than .png and .svg.
    """
    fmt = _image_format(path)
    figure, (ax,) = _figure(1)
    for signal, values in responses.items():
        ax.plot(np.asarray(time, dtype=float), np.asarray(values, dtype=float), label=signal)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(_unit(responses))
    ax.legend(loc="best")
    return _save(figure, path, fmt, title)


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
        drawn as unlabelled lines.

    Raises
    ------
    ValueError
        For an extension other than .png and .svg.
    """
    fmt = _image_format(path)
    figure, (ax,) = _figure(1)
    ax.axhline(0.0, color="0.6", linewidth=0.8)
    ax.axvline(0.0, color="0.6", linewidth=0.8)
    for k, function in enumerate(functions):
        color = f"C{k % 10}"
        name = f"{function.output}/{function.input}" if function.input else f"{function.symbol}(s)"
        poles, zeros = np.asarray(function.poles, complex), np.asarray(function.zeros, complex)
        ax.plot(poles.real, poles.imag, "x", color=color, markersize=9, markeredgewidth=2, label=f"{name} poles")
        if zeros.size:
            ax.plot(zeros.real, zeros.imag, "o", color=color, markersize=9, fillstyle="none", markeredgewidth=2,
                    label=f"{name} zeros")  # fmt: skip
    ax.set_xlabel("real part σ [1/s]")
    ax.set_ylabel("imaginary part ω [rad/s]")
    ax.legend(loc="best")
    return _save(figure, path, fmt, title)
