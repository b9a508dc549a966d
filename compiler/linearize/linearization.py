"""`linearize`: a non-linear circuit's operating point and its small-signal circuit there."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from netc.compiler.nonlinear import NonlinearSystem
from netc.netlist.circuit import Circuit

from .small_signal import small_signal_circuit

__all__ = ["Linearization", "linearization_at", "NOTE"]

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


def linearization_at(system: NonlinearSystem, point: dict, *, at: str = "op") -> Linearization:
    """The `Linearization` of ``system`` at ``point``, a solved point of it (signal -> value, as ``netc op`` gives).

    The compiler solves nothing: `netc.linearize` finds the operating point
    (`netc.solvers.newton`) and calls this.
    """
    x = np.array([point[name] for name in system.unknowns], dtype=float)
    return Linearization(small_signal_circuit(system, x), system.circuit, point, system, x, at)
