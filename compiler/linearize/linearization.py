"""`linearize`: a non-linear circuit's operating point and its small-signal circuit there."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from netc.netlist.circuit import Circuit

from .small_signal import small_signal_circuit

if TYPE_CHECKING:  # the non-linear system and its devices load only for a circuit that has them
    from netc.compiler.nonlinear import NonlinearSystem

__all__ = ["Linearization", "linearization_at", "NOTE", "NOTE_IC"]

#: the note every linearized result carries, in the text output and the JSON
NOTE = "linearized at the DC operating point: the states, inputs and outputs are deviations from it"
#: the note of a model linearized at the .ic state
NOTE_IC = (
    "linearized at the .ic/IC= state, which is no equilibrium: x' = f(x0, u0) + A (x - x0) + B (u - u0), "
    "the states, inputs and outputs deviations from that point; affine is f(x0, u0), and teixeira_zak the "
    "linear model x' = A_tz x + B u exact at x0 (absolute x)"
)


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
        return NOTE if self.at == "op" else NOTE_IC


def linearization_at(system: NonlinearSystem, point: dict, *, at: str = "op") -> Linearization:
    """The `Linearization` of ``system`` at ``point``, a solved point of it (signal -> value, as ``netc op`` gives).

    The compiler solves nothing: `netc.linearize` finds the point
    (`netc.solvers.newton`) and calls this. With ``at="ic"`` the point need
    not be an equilibrium: the currents that do not balance at a node are
    what its capacitors take there, and become the drift sources of the
    affine term (`netc.compiler.linearize.affine`).
    """
    x = np.array([point[name] for name in system.unknowns], dtype=float)
    drift = None
    if at == "ic":
        residual = system.residual(x)
        scale = max(float(np.max(np.abs(residual), initial=0.0)), 1e-300)
        drift = {system.unknowns[k][2:-1]: -float(residual[k]) for k in range(system.nodes)
                 if abs(residual[k]) > 1e-12 * scale}  # fmt: skip
    return Linearization(small_signal_circuit(system, x, drift=drift), system.circuit, point, system, x, at)
