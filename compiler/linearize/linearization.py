"""`linearize`: a non-linear circuit's operating point and its small-signal circuit there."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from netc.compiler.nonlinear import NonlinearSystem, Options, build_system
from netc.netlist.circuit import Circuit

from .small_signal import small_signal_circuit

__all__ = ["Linearization", "linearize", "NOTE"]

#: the note every linearized result carries, in the text output and the JSON
NOTE = "linearized at the DC operating point: the states, inputs and outputs are deviations from it"


@dataclass(frozen=True, eq=False)
class Linearization:
    """A non-linear circuit linearized at a point.

    Attributes
    ----------
    circuit : Circuit
        The small-signal circuit: linear, read by every linear command
        (see `netc.compiler.linearize` for what becomes what).
    source : Circuit
        The non-linear circuit it stands for.
    operating_point : dict
        Signal -> value at the point, as ``netc op`` gives it (node voltages,
        branch currents, internal nodes ``v(Q1#b)``, device vectors
        ``@q1[gm]``); a `netc.solvers.newton.BiasPoint` at the DC operating point.
    system : NonlinearSystem
        The non-linear equations it linearizes.
    x : ndarray
        The unknowns of ``system`` at the point.
    at : str
        ``"op"``: the DC operating point; ``"ic"``: the state of ``.ic``/``IC=``.
    """

    circuit: Circuit
    source: Circuit
    operating_point: dict
    system: NonlinearSystem
    x: np.ndarray
    at: str = "op"

    @property
    def note(self) -> str:
        """What the models compiled from ``circuit`` are (for the text output and the JSON)."""
        return NOTE


def linearize(circuit: Circuit, *, at: str = "op", options: Options | None = None) -> Linearization:
    """The small-signal circuit of ``circuit`` at its DC operating point, and that point.

    Parameters
    ----------
    circuit : a flattened circuit with devices or behavioural sources
    at : ``"op"`` (the DC operating point, what ngspice's ``.ac`` uses)
    options : the Newton options; default the circuit's ``.options``

    Raises
    ------
    CircuitError
        When the circuit's models are refused or no operating point is found
        (`netc.solvers.newton.operating_point` says what was tried).

    Examples
    --------
    >>> import netc
    >>> from netc.compiler.linearize import linearize
    >>> ckt = netc.parse("d\\nV1 1 0 DC 5 AC 1\\nR1 1 2 1k\\nD1 2 0 dm\\n.model dm D(IS=1e-14 CJO=1p)\\n")
    >>> held = linearize(ckt)
    >>> round(held.operating_point["v(2)"], 6), [e.name for e in held.circuit.elements]
    (0.692888, ['V1', 'R1', 'D1.g_d_d', 'D1'])
    """
    from netc.solvers.newton import operating_point

    if at != "op":
        raise ValueError(f"at must be 'op', not {at!r}")
    system = build_system(circuit, options=options)
    point = operating_point(system)
    x = np.array([point[name] for name in system.unknowns], dtype=float)
    return Linearization(small_signal_circuit(system, x), circuit, point, system, x, at)
