"""A reduction's outcome: the reduced model, its measured error, and how it was made."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from netc.compiler.lti.model import StateSpace

from .accuracy import Accuracy
from .grid import FrequencyGrid
from .passivity import Passivity

__all__ = ["Reduction"]


@dataclass(frozen=True, eq=False)
class Reduction:
    """The reduced model and everything said about it.

    Attributes
    ----------
    model : the reduced ``StateSpace``; states ``z1 .. zN``, the circuit's inputs and outputs
    method : ``"prima"``, ``"balanced"`` or ``"prima+balanced"`` (balanced truncation of a PRIMA model)
    reason : why that method (the choice of ``auto``, or that it was asked for)
    accuracy : the errors per input/output pair on ``grid``
    grid : the frequencies the error was measured on
    reference : how the full model's response was computed
    passivity : the passivity findings
    full_unknowns : the MNA unknowns of the full model
    full_states : the full state-space model's order, when it was compiled
    tol : the tolerance asked for (relative to each pair's peak), or None
    error_bound, error_bound_relative : balanced truncation's a-priori bound on
        max |H - Hr| over all frequencies, the largest over the pairs (absolute: 2 x the
        discarded Hankel singular values for one input and one output), and relative
        to each pair's peak (compare with ``error``); None for PRIMA. Each pair's own
        is in ``accuracy``. For ``prima+balanced`` they bound the balanced step only
    hankel : the Hankel singular values, for balanced truncation
    expansion_points : PRIMA's expansion points [rad/s] (real, or imaginary over a band of a circuit with inductors)
    intermediate : the order of the PRIMA model that ``prima+balanced`` balanced, or None
    exact : True when the reduced model reproduces the full one (the Krylov space is
        exhausted, or no Hankel singular value was discarded)
    diagnostics : warnings about the circuit's compilation and the reduction (a tolerance not met)
    operating_point : a non-linear circuit's DC operating point (signal -> value), whose small-signal
        circuit was reduced; else None
    """

    model: StateSpace
    method: str
    reason: str
    accuracy: Accuracy
    grid: FrequencyGrid
    reference: str
    passivity: Passivity
    full_unknowns: int
    full_states: int | None = None
    tol: float | None = None
    hankel: np.ndarray | None = None
    expansion_points: tuple[complex, ...] = ()
    intermediate: int | None = None
    exact: bool = False
    diagnostics: tuple = ()
    operating_point: dict | None = None

    def linearized(self, held) -> Reduction:
        """This reduction as that of the non-linear circuit ``held`` linearizes (a `Linearization` at its DC
        operating point): the model carries compile's note, the JSON the operating point."""
        from dataclasses import replace

        from netc.compiler.linearize.linearization import NOTE

        self.model.notes = (NOTE, *self.model.notes)
        return replace(self, operating_point=dict(held.operating_point))

    @property
    def order(self) -> int:
        return self.model.shape[0]

    @property
    def error(self) -> float:
        """The largest relative error over the pairs: max |H - Hr| / peak |H| on the grid."""
        return self.accuracy.relative

    @property
    def error_bound(self) -> float | None:
        bounds = [e.bound for e in self.accuracy.pairs]
        return None if not bounds or None in bounds else max(bounds)

    @property
    def error_bound_relative(self) -> float | None:
        return self.accuracy.bound

    @property
    def tol_met(self) -> bool | None:
        return None if self.tol is None else self.error <= self.tol

    def to_json(self) -> dict:
        """``compile``'s JSON of the reduced model, plus ``error``, ``method`` and the details."""
        data = self.model.to_json()
        data.update(
            {
                "method": self.method,
                "error": self.error,
                "order": self.order,
                "method_reason": self.reason,
                "error_absolute": self.accuracy.absolute,
                "errors": [e.to_json() for e in self.accuracy.pairs],
                "grid": self.grid.to_json(),
                "reference": self.reference,
                "passivity": self.passivity.to_json(),
                "full_model": {"unknowns": self.full_unknowns, "states": self.full_states},
                "exact": self.exact,
            }
        )
        if self.tol is not None:
            data.update({"tol": self.tol, "tol_met": self.tol_met})
        if self.error_bound is not None:
            data["error_bound"] = self.error_bound
            data["error_bound_relative"] = self.error_bound_relative
        if self.hankel is not None:
            data["hankel_singular_values"] = self.hankel.tolist()
        if self.expansion_points:
            data["expansion_points"] = [[complex(p).real, complex(p).imag] for p in self.expansion_points]
        if self.intermediate is not None:
            data["intermediate_order"] = self.intermediate
        if self.operating_point is not None:  # compile's keys for a small-signal model
            data["operating_point"] = {k: float(v) for k, v in self.operating_point.items()}
            data["at"] = "op"
        return data
