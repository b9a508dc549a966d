"""The transient of a non-linear circuit: d q(x)/dt + F(x, t) = 0, integrated as ngspice integrates it.

`transient` builds the circuit's non-linear system
(`netc.compiler.nonlinear`: F with the devices' currents) and its charges
and fluxes (`netc.solvers.ntran.dynamics`: the linear C matrix once, the
devices' charges at each evaluation), finds the initial point
(`netc.solvers.ntran.start`: the operating point at t = 0 with ``.ic``
held, or ``uic``'s state), integrates with variable steps under ngspice's
truncation-error control, the trapezoid or BDF2 at second order
(``.options method=trap|gear``), Newton's method with the devices' step
limiting at every time point (`netc.solvers.ntran.stepping`), and reports
the outputs on the ``tstep`` grid (`netc.solvers.ntran.output`).

The Jacobian's pattern is fixed when the system is built: the linear part
and its charges are summed once per time point, each Newton iteration only
adds the device stamps to them, and every matrix is factored in the fixed
pivot order SuperLU finds for the run's first one
(`netc.solvers.newton.refactor`), so a large linear part costs what its
sparse factors cost; a system of up to
`netc.compiler.nonlinear.pattern.DENSE_SIZE` unknowns whose factors would
cost more than dense elimination (they fill in) is eliminated dense
(`netc.solvers.newton.linear`). A time point's whole Newton run, devices,
stamps, solves and convergence test, is one compiled call
(`netc.solvers.ntran.compiled`), and the whole time loop around it, from
the second attempt to ``tstop``, one more (`netc.solvers.ntran.run`,
`netc.solvers.ntran.compiled_steps`); a circuit with behavioural sources
runs the same iterations and steps in Python (`netc.solvers.ntran.point`,
`netc.solvers.ntran.stepping`).

`netc.solvers.ntran.linearized` runs the small-signal model at the
operating point beside it (``netc tran --linearized``).

References
----------
ngspice 39, ``src/spicelib/analysis/dctran.c``, ``cktterr.c``, ``src/maths/ni/niiter.c``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from netc.compiler.nonlinear import build_system
from netc.netlist.circuit import Circuit
from netc.netlist.diagnostics import CircuitError
from netc.solvers.timegrid import output_grid
from netc.solvers.waveforms import SourceSignals

from .compiled import CompiledNewton
from .compiled_steps import integrate_compiled
from .dynamics import Dynamics
from .options import TranOptions, tran_options_of
from .output import Sampler
from .point import Point
from .start import initial_point
from .stepping import Trajectory, integrate

__all__ = ["transient", "simulate", "begin", "integrate_from", "Begun", "TranOptions", "Trajectory"]


def transient(circuit: Circuit, *, tstep: float, tstop: float, tstart: float = 0.0, tmax: float | None = None,
              uic: bool = False, outputs: Sequence[str] | None = None) -> tuple[np.ndarray, dict[str, np.ndarray]]:  # fmt: skip
    """The time response of a non-linear circuit on the ``tstep`` grid, as ``(time, {signal: ndarray})``.

    Parameters
    ----------
    circuit : Circuit
    tstep, tstop, tstart : the output grid [s] (`netc.solvers.timegrid.output_grid`); the run starts at t = 0
    tmax : the largest step [s]; default min(tstep, (tstop - tstart) / 50), as ngspice
    uic : start from ``.ic`` and ``IC=`` instead of the operating point
    outputs : the signals to report (default: the netlist's, else every node voltage)

    Raises
    ------
    CircuitError
        For an impossible grid, an operating point that cannot be found, or
        a time point Newton's method cannot solve at the smallest step.

    Examples
    --------
    >>> import netc
    >>> ckt = netc.parse("rect\\nV1 1 0 SIN(0 5 1k)\\nD1 1 2 dm\\nR1 2 0 1k\\nC1 2 0 10u\\n.model dm d(is=1e-14)\\n")
    >>> t, y = transient(ckt, tstep=0.25e-3, tstop=1e-3, outputs=["v(2)"])
    >>> print(" ".join(f"{v:.1f}" for v in y["v(2)"][1:]))  # ngspice 39 at reltol 1e-6: the same
    4.3 4.2 4.1 4.0
    """
    grid = output_grid(tstep, tstop, tstart)
    tmax = min(tstep, (tstop - tstart) / 50) if tmax is None else float(tmax)
    if not tmax > 0:
        raise CircuitError.at(None, f"the largest transient step must be positive, not {tmax:g} s")
    time, responses, _ = simulate(circuit, grid=grid, tstep=tstep, tstop=tstop, tmax=tmax, uic=uic, outputs=outputs)
    return time, responses


class Begun(NamedTuple):
    """What a run integrates from (`begin`): the system's charges, the tran options, the sources' waves, the
    sampler of the outputs, and the initial point."""

    dynamics: Dynamics
    options: TranOptions
    signals: SourceSignals
    sampler: Sampler
    point: Point


def begin(circuit: Circuit, *, grid: np.ndarray, tstep: float, tstop: float, uic: bool,
          outputs: Sequence[str] | None = None) -> Begun:  # fmt: skip
    """`simulate`'s set-up and initial point: the system built once, and the operating point at t = 0 (or
    ``uic``'s state)."""
    system = build_system(circuit)
    options = tran_options_of(circuit)
    dynamics = Dynamics(system)
    signals = SourceSignals.from_sources(system.index.sources, tstep=tstep, tstop=tstop)
    sampler = Sampler(system, grid, outputs)
    point = initial_point(dynamics, signals.values(np.zeros(1))[:, 0], uic=uic)
    return Begun(dynamics, options, signals, sampler, point)


def integrate_from(begun: Begun, *, tstep: float, tstop: float, tmax: float, compiled: bool = True,
        compiled_steps: bool | None = None) -> tuple[np.ndarray, dict[str, np.ndarray], Trajectory]:  # fmt: skip
    """`simulate`'s time loop from its `begin`: the grid, the responses on it, and the `Trajectory`."""
    dynamics, options, signals, sampler, point = begun
    if compiled and compiled_steps is not False and CompiledNewton.applies(dynamics):
        trajectory = integrate_compiled(dynamics, signals, point, tstop=tstop, tmax=tmax, tstep=tstep,
                                        options=options, on_step=sampler)  # fmt: skip
    else:
        trajectory = integrate(dynamics, signals, point, tstop=tstop, tmax=tmax, tstep=tstep, options=options,
                               on_step=sampler, compiled=compiled)  # fmt: skip
    if sampler.grid[0] == 0.0:
        sampler.x[0] = point.x
    return sampler.grid, sampler.responses(signals), trajectory


def simulate(circuit: Circuit, *, grid: np.ndarray, tstep: float, tstop: float, tmax: float, uic: bool,
             outputs: Sequence[str] | None = None, compiled: bool = True, compiled_steps: bool | None = None,
             ) -> tuple[np.ndarray, dict[str, np.ndarray], Trajectory]:  # fmt: skip
    """`transient` on a given grid, with the `Trajectory` of accepted points (for tests and benchmarks):
    `begin`, then `integrate_from`.

    ``compiled=False`` runs Newton's iterations and the step control in Python
    (`netc.solvers.ntran.stepping.integrate`); with the compiled iterations,
    ``compiled_steps=False`` runs the step control alone in Python (else it is
    compiled, `netc.solvers.ntran.compiled_steps`, where the iterations are).
    All give the same steps, to rounding.
    """
    begun = begin(circuit, grid=grid, tstep=tstep, tstop=tstop, uic=uic, outputs=outputs)
    return integrate_from(begun, tstep=tstep, tstop=tstop, tmax=tmax, compiled=compiled, compiled_steps=compiled_steps)
