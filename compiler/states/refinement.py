"""The dense reduction's states and relations, with the model from the exact solve of the MNA equations.

The dense reduction (``netc.compiler.states.reduction``) decides which candidates are
states and how the others follow them, q = K z + sum_k J[k] u^(k), through
changes of coordinates that are not orthogonal (T^-1): where time constants
spread over six decades or more its A is accurate only to about 1e-8 of
||A||, and its relations carry errors of the same kind, so solving the MNA
equations with them (``netc.compiler.states.state_solve``) is not yet exact either.
But an eliminated candidate's value q_e = P_e x is what the MNA equations
fix once z and u are given, whatever relations the solve was fed (except
through the derivative of another eliminated candidate, a current-controlled
source sensing a capacitor's current: one pass more for each such link).
Read off the solve, the relations are exact to rounding; the solve that
reproduces the relations it was fed (usually the second) gives the model.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from netc.compiler.mna.descriptor import Descriptor
from netc.netlist.circuit import Circuit

from .btf import StructurallySingular, clean
from .candidates import Candidates
from .reduction import DenseReduction, Realization, trim_orders
from .state_solve import Solved, solve_state_equations

__all__ = ["refine"]


def _read(solved: Solved, P: np.ndarray, rate: float, rtol: float) -> tuple[list[np.ndarray], np.ndarray]:
    """The relations [K, J[0], J[1], ...] of q = P x read off a solve, and the size of each candidate's:
    the largest bound of its terms, a u^(k) term weighed by rate^k (the scale of d/dt). Derivative
    terms below ``rtol`` of that size are rounding, and dropped."""
    bound = np.abs(P) @ solved.X_bound
    relations, bounds = solved.blocks(clean(P @ solved.X, bound)), solved.blocks(bound)
    weights = rate ** np.arange(-1, len(relations) - 1).clip(0)  # 1 for K and J[0], then rate, rate^2, ...
    size = np.max([b.max(axis=1, initial=0.0) * w for b, w in zip(bounds, weights)], axis=0)
    relations[2:] = [
        np.where(np.abs(j) * w <= rtol * size[:, None], 0.0, j) for j, w in zip(relations[2:], weights[2:])
    ]
    return [relations[0], *trim_orders(relations[1:])], size


def _change(fed: list[np.ndarray], read: list[np.ndarray], size: np.ndarray, rate: float) -> float:
    """How far the relations fed to a solve are from those read off it: the largest difference
    (of a u^(k) term weighed by rate^k) relative to its candidate's size, infinite where that is zero."""
    count = max(len(fed), len(read))
    fed, read = ([*terms, *[np.zeros_like(terms[-1])] * (count - len(terms))] for terms in (fed, read))
    weights = rate ** np.arange(-1, count - 1).clip(0)
    difference = np.max([np.abs(a - b).max(axis=1, initial=0.0) * w for a, b, w in zip(fed, read, weights)], axis=0)
    if np.any(difference[size == 0] > 0):
        return np.inf
    return float((difference[size > 0] / size[size > 0]).max(initial=0.0))


def refine(
    circuit: Circuit,
    descriptor: Descriptor,
    candidates: Candidates,
    dense: DenseReduction,
    rate: Callable[[np.ndarray], float],
    *,
    rtol: float = 1e-10,
) -> Realization | None:
    """The state equations in the dense reduction's states, from the exact solve; ``rate(A)`` is a
    typical rate of the circuit [1/s] with state matrix A, the scale of d/dt that input-derivative
    terms are weighed with (A from the first solve).

    The first pass solves with the dense reduction's relations and only reads the relations off
    the solve (a model is as sensitive to errors in its relations as to errors in A, so even
    relations good to 1e-12 do not give A to 1e-9). Each further pass solves with the relations
    read before, until a solve reproduces them to ``rtol`` of their size: its model is the
    result. When instead they stop coming closer, or the solve finds the equations numerically
    singular, the eliminated candidates are not fixed by z and u alone: the dense reduction took
    a near-degeneracy as exact, only its own model (``DenseReduction.realization``) is consistent
    with that, and the result is None.
    """
    keep = np.zeros(len(candidates), bool)
    keep[list(dense.selected)] = True
    P = candidates.P.toarray()

    def solve(relations):
        return solve_state_equations(circuit, descriptor, candidates, keep, relations[0], relations[1:], dense=True)

    try:
        first = solve([dense.K, *dense.J])
        scale = rate(first.blocks(first.W[list(dense.selected)])[0])
        relations, _ = _read(first, P, scale, rtol)
        previous = np.inf
        for _ in range(len(candidates)):  # one pass for each link of a chain of eliminated candidates at most
            solved = solve(relations)
            read, size = _read(solved, P, scale, rtol)
            change = _change(relations, read, size, scale)
            if change <= rtol:
                return _realization(solved, dense, relations)
            if change >= previous:
                break
            relations, previous = read, change
    except StructurallySingular:
        pass
    return None


def _realization(solved: Solved, dense: DenseReduction, relations: list[np.ndarray]) -> Realization:
    """The realization of the dense reduction's states with the model of ``solved`` and the relations it was fed."""
    A, *B = solved.blocks(solved.W[list(dense.selected)])
    C, *D = solved.blocks(solved.Y)
    K, *J = relations
    return Realization(dense.selected, A, trim_orders(B), C, trim_orders(D), K, trim_orders(J), dense.margin)
