"""Plots of responses, of the s-plane and of loci, written to PNG or SVG files.

matplotlib is the optional extra ``plot`` (``pip install netc[plot]``). The
figures are built with ``matplotlib.figure.Figure`` and the Agg canvas, not
pyplot: nothing opens a window, no global figure state is kept, and the
functions work without a display. Each function returns the ``Figure`` it
saved, whose axes hold one line per trace (labelled by signal) for tests and
notebooks.

==================  ==========================================================
function            what it draws
==================  ==========================================================
``bode``            magnitude [dB] over phase [deg] (unwrapped), optionally
                    with the straight-line asymptotes of each response
``time_plot``       responses against time, volts and amperes on separate
                    axes, time in s, ms, µs or ns as suits the range
``pole_zero_map``   poles (x) and zeros (o), equal axes, markers unclipped
``nyquist``         H(jw) for w from -inf to inf around the point -1
``root_locus``      the closed-loop poles of 1 + k L(s) for k >= 0
``sweep_plot``      outputs against a swept value (.dc, .step), a trace per signal and step
``phase_plot``      trajectories of two signals from several initial states, the
                    equilibrium marked (``netc tran --phase``)
==================  ==========================================================
"""

from ._figure import IMAGE_FORMATS, _unit, time_unit
from .phase import phase_plot
from .responses import bode, time_plot
from .splane import nyquist, pole_zero_map, root_locus
from .sweeps import sweep_plot

__all__ = [
    "bode",
    "time_plot",
    "sweep_plot",
    "phase_plot",
    "pole_zero_map",
    "nyquist",
    "root_locus",
    "time_unit",
    "IMAGE_FORMATS",
    "_unit",
]
