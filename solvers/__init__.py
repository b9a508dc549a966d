"""Responses of compiled models: DC operating point, AC sweeps and transients.

Conventions, stated once for the package:

- Models come from ``compiler``: a sparse MNA ``Descriptor``
  (E x' = A x + B u, y = C x + F x' + D u) or a ``StateSpace``
  (x' = A x + B u, y = C x + D u). Solvers never read a netlist.
- Units: time in seconds, frequency in hertz (``freqs``) and the Laplace
  variable s = j 2 pi f in rad/s; sources in volts or amperes.
- Results are keyed by signal name (``v(2)``, ``i(L1)``), one array per
  signal over the returned time or frequency axis, never squeezed.
- SPICE (ngspice) semantics: AC inputs superpose every source's
  ``AC mag phase`` (phase in degrees); ``.op`` and the transient's initial
  state take capacitors open and inductors shorted; omitted waveform
  parameters take ngspice's defaults (``netc.solvers.waveforms``); transient
  output is on the grid tstart, tstart + tstep, ..., with tstop appended
  when the grid does not land on it (``netc.solvers.timegrid``).

The names below are imported on first use, as ``netc.compiler``'s are: a
command that needs one solver (the Newton iteration of ``netc op``) does not
import the AC and transient machinery with its scipy modules by importing
the package. A name imported on first use cannot be a submodule's name
(importing the submodule would replace it): the AC sweep and the transient
are ``netc.solvers.ac.ac`` and ``netc.solvers.transient.transient``.
"""

from netc.netlist.lazy import lazy_attributes

__all__ = ["sweep_frequencies", "operating_point", "step_response", "impulse_response", "decompose"]

_LAZY = {
    "sweep_frequencies": ("netc.solvers.sweep", "sweep_frequencies"),
    "operating_point": ("netc.solvers.dc", "operating_point"),
    "step_response": ("netc.solvers.responses", "step_response"),
    "impulse_response": ("netc.solvers.responses", "impulse_response"),
    "decompose": ("netc.solvers.responses", "decompose"),
}

__getattr__ = lazy_attributes("netc.solvers", _LAZY)


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
