"""The root locus of a loop gain: the poles of the unity negative feedback loop 1 + k L(s) = 0 for k >= 0.

With L realized as (A, b, c, d), the loop u = -k y closes to
A_k = A - k b c / (1 + k d), whose eigenvalues are the closed-loop poles
(never the roots of a characteristic polynomial's coefficients). The gains
run from 0 to 1e4 times the gain that makes |k L| = 1 at the middle of L's
roots, refined wherever a pole moves more than 2 % of the plot's scale
between two gains; consecutive sets of poles are matched by least total
distance, so each column of the result is one branch.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as la
from scipy.optimize import linear_sum_assignment

from netc.netlist.diagnostics import CircuitError

from .realization import controllable_form
from .transfer import TransferFunction

__all__ = ["root_locus"]


def _matched(previous: np.ndarray, current: np.ndarray) -> np.ndarray:
    """``current`` reordered so that each pole follows the nearest one of ``previous``."""
    cost = np.abs(previous[:, None] - current[None, :])
    _, order = linear_sum_assignment(cost)
    return current[order]


def root_locus(h: TransferFunction, *, points: int = 300, refinements: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """``(gains, poles)``: the closed-loop poles of 1 + k h(s) = 0, ``poles[i, j]`` on branch j at ``gains[i]``.

    The gains include 0 (the open-loop poles) and 1 (the loop as given).

    Raises
    ------
    CircuitError
        For an improper h (no state-space realization) or one without poles.

    Examples
    --------
    L = 1 / (s (s + 2)): s^2 + 2 s + k = 0, so the branches meet at -1 for k = 1.

    >>> gains, poles = root_locus(TransferFunction([], [0.0, -2.0], 1.0))
    >>> k = int(np.flatnonzero(gains == 1.0)[0])
    >>> np.round(np.sort_complex(poles[k]), 6).tolist()
    [(-1+0j), (-1+0j)]
    """
    if not h.is_proper:
        raise CircuitError.at(None, f"{h.output}/{h.input} is improper: no root locus of an improper loop gain")
    if h.poles.size == 0:
        raise CircuitError.at(None, "the loop gain has no poles: its closed loop has none either")
    A, B, C, D = controllable_form(h.num, h.den).dense()
    b, c, d = B[:, 0], C[0], float(D[0, 0])
    roots = np.concatenate([h.poles, h.zeros])
    scale = max(np.abs(roots).max(), 1e-300)
    middle = float(np.exp(np.mean(np.log(np.abs(roots[roots != 0]))))) if np.any(roots != 0) else 1.0
    reference = 1.0 / max(abs(complex(h(1j * middle))), 1e-300)
    gains = np.unique(np.concatenate([[0.0, 1.0], reference * np.geomspace(1e-4, 1e4, points)]))
    gains = gains[np.abs(1.0 + gains * d) > 1e-12]  # 1 + k d = 0: an ill-posed loop at that gain

    def poles_at(k: float) -> np.ndarray:
        return la.eigvals(A - k * np.outer(b, c) / (1.0 + k * d))

    found = {float(k): poles_at(k) for k in gains}
    for _ in range(refinements):
        ordered = sorted(found)
        added = False
        for k0, k1 in zip(ordered, ordered[1:]):
            if np.abs(_matched(found[k0], found[k1]) - found[k0]).max() > 0.02 * scale:
                middle_gain = np.sqrt(k0 * k1) if k0 > 0 else k1 / 2.0
                if abs(1.0 + middle_gain * d) > 1e-12:
                    found[float(middle_gain)] = poles_at(middle_gain)
                    added = True
        if not added or len(found) > 4000:
            break
    ordered = sorted(found)
    branches = [np.sort_complex(found[ordered[0]])]
    for k in ordered[1:]:
        branches.append(_matched(branches[-1], found[k]))
    return np.array(ordered), np.array(branches)
