"""The responses of a non-linear transient on the ``tstep`` grid, from the integrator's own polynomial.

Between two accepted points the unknowns are interpolated by the
polynomial the step's formula integrated: the parabola through the last
three points after a second-order step (the points of one smooth stretch,
no breakpoint between them), the line through the last two after a
first-order one. The outputs are ``y = C x + F x' + D u`` over the
unknowns (`netc.compiler.mna.outputs`), ``x'`` the polynomial's slope and
``u`` the sources' exact values at each output time.
"""

from __future__ import annotations

import numpy as np

from netc.compiler.devices.compiled import kernel
from netc.compiler.mna.outputs import output_matrices, resolve_outputs
from netc.compiler.nonlinear import NonlinearSystem
from netc.netlist.behavioural import BehaviouralVoltage
from netc.netlist.diagnostics import CircuitError
from netc.netlist.kinds import KIND_NAMED

from .stepping import Trajectory

__all__ = ["Sampler"]


class Sampler:
    """Samples the unknowns onto ``grid`` as the trajectory grows, step by step (``on_step``)."""

    def __init__(self, system: NonlinearSystem, grid: np.ndarray, outputs):
        circuit = system.circuit
        self.signals = resolve_outputs(circuit, outputs)
        _refuse_device_currents(circuit, self.signals)
        c, f, d = output_matrices(self.signals, system.index)
        c.resize((c.shape[0], system.size))  # the internal nodes' columns, after the MNA's: zero
        f.resize((f.shape[0], system.size))
        self.c, self.f, self.d = c, f, d
        self.grid = grid
        self.x = np.zeros((len(grid), system.size))
        self.slope = np.zeros((len(grid), system.size))
        self.next = 0
        self._due = float(grid[0]) if len(grid) else np.inf  # the next grid time still to sample

    def __call__(self, trajectory: Trajectory) -> None:
        times, states = trajectory.times, trajectory.states
        reach = times[-1] * (1 + 1e-12) + 1e-300  # the grid times up to here are sampled now
        if reach < self._due:
            return
        stop = int(np.searchsorted(self.grid, reach, side="right"))
        self._due = float(self.grid[stop]) if stop < len(self.grid) else np.inf
        at = self.grid[self.next : stop]
        quadratic = trajectory.orders[-1] == 2 and len(times) >= 3 and not trajectory.corners[-2]
        if quadratic:
            _parabola(self.x[self.next : stop], self.slope[self.next : stop], at, *times[-3:], *states[-3:])
        elif len(times) >= 2:
            _line(self.x[self.next : stop], self.slope[self.next : stop], at, *times[-2:], *states[-2:])
        else:
            self.x[self.next : stop] = states[-1]
        self.next = stop

    def responses(self, signals) -> dict[str, np.ndarray]:
        """Output signal -> its values on the grid; ``signals`` gives the sources there."""
        u = signals.values(self.grid)
        y = (self.c @ self.x.T) + (self.f @ self.slope.T) + (self.d @ u)
        return {str(s): np.asarray(y[k]).ravel() for k, s in enumerate(self.signals)}


@kernel
def _parabola(x, slope, at, ta, tb, tc, xa, xb, xc):
    """Rows of ``x`` and ``slope``: the parabola through (ta, xa), (tb, xb), (tc, xc) and its slope at ``at``."""
    for r in range(at.shape[0]):
        t = at[r]
        la = (t - tb) * (t - tc) / ((ta - tb) * (ta - tc))
        lb = (t - ta) * (t - tc) / ((tb - ta) * (tb - tc))
        lc = (t - ta) * (t - tb) / ((tc - ta) * (tc - tb))
        da = (2 * t - tb - tc) / ((ta - tb) * (ta - tc))
        db = (2 * t - ta - tc) / ((tb - ta) * (tb - tc))
        dc = (2 * t - ta - tb) / ((tc - ta) * (tc - tb))
        for i in range(xa.shape[0]):
            x[r, i] = la * xa[i] + lb * xb[i] + lc * xc[i]
            slope[r, i] = da * xa[i] + db * xb[i] + dc * xc[i]


@kernel
def _line(x, slope, at, ta, tb, xa, xb):
    """Rows of ``x`` and ``slope``: the line through (ta, xa), (tb, xb) and its slope at ``at``."""
    for r in range(at.shape[0]):
        w = (at[r] - ta) / (tb - ta)
        for i in range(xa.shape[0]):
            x[r, i] = (1 - w) * xa[i] + w * xb[i]
            slope[r, i] = (xb[i] - xa[i]) / (tb - ta)


def _refuse_device_currents(circuit, signals) -> None:
    """A device's or behavioural current source's current is not an unknown: refuse it by name."""
    for signal in signals:
        if signal.kind != "i":
            continue
        element = circuit.element(signal.a)
        if KIND_NAMED[element.kind].nonlinear and not isinstance(element, BehaviouralVoltage):
            raise CircuitError.at(signal.span, f"{signal}: netc tran does not report the current of {element.name}",
                                  "ask for a node voltage, or the current of a 0 V source in series")  # fmt: skip
