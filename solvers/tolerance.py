"""Per-unknown local error tolerances of the transient steps: rtol times each unknown's scale.

Each unknown's error must stay within ``rtol`` of the largest |x| it has
had, and never below 1e-2 of the largest of its kind (node voltages, branch
currents) nor of its DC reference; the floors of the two kinds are tied
through a typical conductance of the circuit, so that neither is ever zero
while the other is not (see ``netc.solvers.implicit``).
"""

from __future__ import annotations

import numpy as np

from .ordering import Ordered

__all__ = ["Tolerance", "conductance"]

#: an unknown's scale is at least this fraction of the largest of its kind
_FULL_SCALE = 1e-2


class Tolerance:
    """Per-unknown error tolerances: rtol times each unknown's scale (see the module docstring).

    The floors of the two kinds are tied through ``conductance``, a typical
    conductance of the circuit [S] (:func:`conductance`): a current's floor
    is at least the voltages' floor times it, and a voltage's at least the
    currents' over it. Without that tie a kind whose DC reference is zero
    (the branch currents of a circuit whose sources feed only capacitors and
    controlled sources) would get no floor at all, and a current that starts
    from zero would be held to 1e-300 A until the step collapsed. Tied
    through the circuit's own conductance, the floors scale with its
    impedance level, as every other scale here does.

    ``weight``, when given, is the diagonal of E: :meth:`ratio` with ``weighted``
    measures an error in charge units against the tolerances times |E|.
    """

    def __init__(
        self, x0: np.ndarray, reference: np.ndarray, kinds: np.ndarray, rtol: float, *, conductance: float, weight=None
    ):
        self.rtol = rtol
        self.conductance = conductance
        self.scale = np.maximum(np.abs(x0), 1e-3 * np.abs(reference))
        self.kinds = np.array([kinds == 0, kinds != 0], dtype=float)  # 1 where an unknown is of the kind
        self.floor = _FULL_SCALE * (self.kinds * np.maximum(self.scale, np.abs(reference))).max(axis=1, initial=0.0)
        self.weight = None if weight is None else np.abs(weight)
        self.inverse, self.weighted = np.empty(x0.size), np.zeros(x0.size)
        self.update(x0)

    def update(self, x: np.ndarray) -> None:
        """Take in x on a leading part of the unknowns (the scales of the others stay as they were)."""
        m = x.size
        scale = self.scale[:m]
        np.maximum(scale, np.abs(x), out=scale)
        np.maximum(self.floor, _FULL_SCALE * (self.kinds[:, :m] * scale).max(axis=1, initial=0.0), out=self.floor)
        if self.conductance > 0:  # each kind's floor is at least the other's through the circuit's conductance
            volts, amperes = self.floor
            self.floor[:] = max(volts, amperes / self.conductance), max(amperes, volts * self.conductance)
        self.cover(m)

    def cover(self, m: int) -> None:
        """Compute the tolerances of the first m unknowns from the scales as they are."""
        tolerance = np.maximum(self.scale[:m], self.floor @ self.kinds[:, :m])
        tolerance *= self.rtol
        tolerance += 1e-300
        np.divide(1.0, tolerance, out=self.inverse[:m])
        if self.weight is not None:  # rows without charge have no charge error
            weight = self.weight[:m]
            np.divide(self.inverse[:m], weight, out=self.weighted[:m], where=weight > 0)

    def ratio(self, error: np.ndarray, *, weighted: bool = False) -> float:
        """The largest |error| over its tolerance (error on a leading part of the unknowns)."""
        if error.size == 0:
            return 0.0
        return float(np.max(np.abs(error) * (self.weighted if weighted else self.inverse)[: error.size]))


def conductance(pencil: Ordered, kinds: np.ndarray) -> float:
    """The median |A_ii| of the node rows that have one [S]: what a node typically conducts to the rest.

    0 when no node row has a diagonal entry (the floors are then left untied).
    """
    diagonal = np.abs(pencil.A.diagonal())
    nodes = diagonal[(kinds == 0) & (diagonal > 0)]
    return float(np.median(nodes)) if nodes.size else 0.0
