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
"""

from .ac import ac
from .dc import operating_point
from .responses import decompose, impulse_response, step_response
from .sweep import sweep_frequencies
from .transient import transient

__all__ = [
    "sweep_frequencies",
    "operating_point",
    "ac",
    "transient",
    "step_response",
    "impulse_response",
    "decompose",
]
