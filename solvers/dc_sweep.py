"""``.dc`` sweeps: the DC operating point at each value of one swept quantity, or of two nested ones.

Each point is the circuit with the swept values put in (a source's DC
value, a resistance, the temperature or a ``.param``) solved by one call,
`DcPoints.solve`, which is given the previous point's unknowns as its
first guess (the continuation a non-linear solve wants; a linear one needs
none). Sources and resistors are put into the circuit as it is; the
temperature and parameters need the netlist built again (``rebuild``),
since every value that depends on them changes. The MNA equations are
assembled once (`netc.solvers.restamp`); while only sources change, one LU
factorization serves every point.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from typing import NamedTuple

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from netc.netlist.circuit import Circuit, DcSweep
from netc.netlist.diagnostics import CircuitError
from netc.netlist.sweeps import linear_values

from .restamp import Restamp
from .singular import SINGULAR_PIVOT, equilibrate, singular_error, undetermined

__all__ = ["DcSweepResult", "DcPoints", "NonlinearPoints", "dc_points", "dc_sweep", "with_value"]

#: a circuit built again with top-level parameters and a temperature (``netc.netlist.variants.Deck.circuit``)
Rebuild = Callable[..., Circuit]


class DcSweepResult(NamedTuple):
    """The swept values and the outputs: each an array (n1,) for one sweep, (n2, n1) for two (outer first)."""

    sweep: DcSweep
    values: np.ndarray
    values2: np.ndarray | None
    outputs: dict[str, np.ndarray]


class DcPoints:
    """The DC operating point of circuits of one structure, for ``outputs``; the one solve a sweep calls.

    Capacitors are open, inductors shorted, each source at its DC value.
    """

    def __init__(self, circuit: Circuit, outputs: Sequence[str] | None = None):
        self.restamp = Restamp(circuit, outputs)
        self.outputs = self.restamp.outputs
        self._factored = None  # (A, factorization) of the last matrix factored

    def solve(self, circuit: Circuit, *, guess: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """The outputs y and the MNA unknowns x of ``circuit`` at its DC operating point.

        ``guess`` (the previous point's x) is where an iterative solve would
        start; the linear equations are solved directly and do not need it.

        Raises
        ------
        CircuitError
            When the DC equations are singular (it names the floating nodes).
        """
        desc = self.restamp.descriptor(circuit)
        u = desc.dc_inputs()
        rhs = -(desc.B @ u) if desc.B.shape[1] else np.zeros(desc.size)
        x = self._factor(desc)(rhs) if desc.size else np.zeros(0)
        y = desc.C @ x + (desc.D @ u if desc.D.shape[1] else 0.0)
        return np.atleast_1d(y), x

    def _factor(self, desc) -> Callable[[np.ndarray], np.ndarray]:
        if self._factored is not None and self._factored[0] is desc.A:
            return self._factored[1]
        scaled, r, c = equilibrate(sp.csr_array(desc.A, dtype=float))
        try:
            lu = spla.splu(scaled)
            ok = np.min(np.abs(lu.U.diagonal())) > SINGULAR_PIVOT
        except RuntimeError:
            ok = False
        if not ok:
            raise singular_error(desc.unknowns, undetermined(desc.A))

        def solve(rhs: np.ndarray) -> np.ndarray:
            return c * lu.solve(r * rhs)

        self._factored = (desc.A, solve)
        return solve


class NonlinearPoints:
    """The operating point of a circuit with devices or behavioural sources at each point, by Newton's method.

    Each point is solved as ``netc op`` solves it (`netc.solvers.newton`: device
    limiting, then gmin and source stepping where plain Newton fails), so each
    value of the sweep agrees with ngspice's operating point there.
    """

    def __init__(self, circuit: Circuit, outputs: Sequence[str] | None = None):
        from netc.compiler.mna.outputs import resolve_outputs

        self.signals = resolve_outputs(circuit, outputs)
        self.outputs = tuple(str(signal) for signal in self.signals)

    def solve(self, circuit: Circuit, *, guess: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """The outputs y at ``circuit``'s operating point, and the unknowns' values in the operating point's order."""
        from netc.compiler.nonlinear import build_system

        from .newton import operating_point

        values = operating_point(build_system(circuit))
        lookup = {name.lower(): value for name, value in values.items()}

        def voltage(node: str | None) -> float:
            return 0.0 if node is None or node.lower() in ("0", "gnd") else lookup[f"v({node.lower()})"]

        y = [
            lookup[f"i({signal.a.lower()})"] if signal.kind == "i" else voltage(signal.a) - voltage(signal.b)
            for signal in self.signals
        ]
        return np.array(y, dtype=float), np.array(list(values.values()), dtype=float)


def dc_points(circuit: Circuit, outputs: Sequence[str] | None = None) -> DcPoints | NonlinearPoints:
    """The solver of ``circuit``'s DC points: one LU shared by the points of a linear circuit, Newton for a non-linear one."""

    return NonlinearPoints(circuit, outputs) if circuit.nonlinear else DcPoints(circuit, outputs)


def with_value(circuit: Circuit, sweep: DcSweep, value: float) -> Circuit:
    """``circuit`` with the swept source's DC value or the swept resistance set to ``value``."""
    position = next(k for k, e in enumerate(circuit.elements) if e.name == sweep.source)
    element = circuit.elements[position]
    if sweep.kind == "source":
        changed = dataclasses.replace(element, dc=value)
    else:
        changed = dataclasses.replace(element, resistance=value, ac_resistance=None)
    elements = circuit.elements[:position] + (changed,) + circuit.elements[position + 1 :]
    return dataclasses.replace(circuit, elements=elements)


def dc_sweep(circuit: Circuit, sweep: DcSweep, *, outputs: Sequence[str] | None = None,
             rebuild: Rebuild | None = None) -> DcSweepResult:  # fmt: skip
    """The DC operating point of ``outputs`` over ``sweep`` (and its ``sweep2``, the outer one).

    Parameters
    ----------
    circuit : the circuit as read
    sweep : the inner sweep; ``sweep.sweep2`` the outer one, or None
    outputs : signals (default: the netlist's ``.print``/``.save``, else every node voltage)
    rebuild : ``rebuild(params={...}, temperature=...)`` -> the circuit built again;
        needed when a sweep is of ``TEMP`` or a ``.param``

    Returns
    -------
    DcSweepResult

    Raises
    ------
    CircuitError
        When a point's DC equations are singular, or a sweep needs ``rebuild`` and has none.

    Examples
    --------
    >>> import netc
    >>> ckt = netc.parse("divider\\nV1 1 0 0\\nR1 1 2 1k\\nR2 2 0 3k\\n.dc V1 0 2 1\\n")
    >>> result = dc_sweep(ckt, ckt.analyses[0], outputs=["v(2)"])
    >>> result.values.tolist(), result.outputs["v(2)"].tolist()
    ([0.0, 1.0, 2.0], [0.0, 0.75, 1.5])
    """
    outer = sweep.sweep2
    values = np.array(linear_values(sweep.start, sweep.stop, sweep.step))
    values2 = np.array(linear_values(outer.start, outer.stop, outer.step)) if outer else None
    for s in (sweep, outer):
        if s is not None and s.kind in ("temp", "param") and rebuild is None:
            raise CircuitError.at(s.span, f".dc {s.source}: sweeping {s.source} needs the netlist to build again",
                                  "pass the netc.Deck of the netlist instead of its circuit")  # fmt: skip
    points: DcPoints | NonlinearPoints | None = None
    rows, guess = [], None
    for value2 in values2 if outer else [None]:
        row = []
        for value in values:
            assigned = [(sweep, value)] + ([(outer, value2)] if outer else [])
            point = _circuit_at(circuit, assigned, rebuild)
            points = points or dc_points(point, outputs)
            y, guess = points.solve(point, guess=guess)
            row.append(y)
        rows.append(np.array(row).reshape(len(values), -1))
    names = points.outputs
    table = np.array(rows)  # (n2, n1, outputs)
    return DcSweepResult(sweep, values, values2,
                         {name: table[:, :, k] if outer else table[0, :, k] for k, name in enumerate(names)})  # fmt: skip


def _circuit_at(circuit: Circuit, assigned: list[tuple[DcSweep, float]], rebuild: Rebuild | None) -> Circuit:
    """The circuit with each swept quantity at its value: built again for temperature and parameters."""
    params = {s.source: v for s, v in assigned if s.kind == "param"}
    temperature = next((v for s, v in assigned if s.kind == "temp"), None)
    if params or temperature is not None:
        circuit = rebuild(params=params, temperature=temperature)
    for s, v in assigned:
        if s.kind in ("source", "resistor"):
            circuit = with_value(circuit, s, v)
    return circuit
