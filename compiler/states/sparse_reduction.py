"""The sparse reduction for large circuits: state equations without a dense matrix anywhere.

The states are the normal tree's and the eliminated candidates follow their
fundamental loops and cutsets (``netc.compiler.states.relations``, coefficients +-1);
with them the MNA equations are solved by ``netc.compiler.states.state_solve``, whose
block triangular solve keeps a ladder's A tridiagonal-like and costs linear
time. Loops or cutsets through controlled sources, op-amps and perfect
coupling are left to the dense reduction.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from netc.compiler.mna.descriptor import Descriptor
from netc.compiler.mna.unknowns import Unknowns
from netc.netlist.circuit import Circuit

from .btf import StructurallySingular, clean
from .candidates import Candidates
from .derivatives import ShiftedModel
from .relations import topological_relations
from .state_solve import solve_state_equations

__all__ = ["SparseRealization", "reduce_sparse"]

#: a u' term below this fraction of its output's u term over the circuit's rate is rounding noise
#: (the rule ``netc.compiler.states.derivatives`` applies to the dense reduction's terms)
_DERIVATIVE_RTOL = 1e-9

#: a u' term that moves by as much as itself when every charge of the equations moves by this fraction
#: of itself (64 eps, the rounding ``btf.clean`` allows a sum) is rounding, however large next to its scale
_JITTER = 2.0**-46


@dataclass(frozen=True, eq=False)
class SparseRealization:
    """The parts of a reduction the compiler reports: the states and q = K z + J[0] u."""

    selected: tuple[int, ...]
    K: sp.csr_array
    J: tuple[sp.csr_array, ...]


def reduce_sparse(
    circuit: Circuit,
    descriptor: Descriptor,
    index: Unknowns,
    candidates: Candidates,
    keep: np.ndarray,
    *,
    dense_below: int = 400,
) -> tuple[SparseRealization, ShiftedModel]:
    """State equations in the kept candidates: sparse matrices, or dense arrays for
    systems of fewer than ``dense_below`` unknowns (the same algorithm either way).

    Raises
    ------
    relations.Unsupported, btf.StructurallySingular
        When the circuit needs the dense reduction.
    """
    Kc, Jc = topological_relations(circuit, candidates, keep, index)
    kept = np.flatnonzero(keep)
    realization = SparseRealization(tuple(int(i) for i in kept), Kc, (Jc,))
    dense = descriptor.size + len(candidates) <= dense_below  # scipy.sparse costs more than it saves on small systems
    solved = solve_state_equations(circuit, descriptor, candidates, keep, Kc, (Jc,), dense=dense)
    (A, B0, B1), (A_bound, B0_bound, B1_bound) = solved.blocks(solved.W[kept]), solved.blocks(solved.W_bound[kept])
    (Cr, D0, D1), (C_bound, D0_bound, _) = solved.blocks(solved.Y), solved.blocks(solved.Y_bound)
    shift = B1 if _any(B1) else None
    if _any(D1):
        D1 = clean(D1, (D0_bound + C_bound @ B1_bound) / _rate(A), rtol=_DERIVATIVE_RTOL)
    if _any(D1):
        D1 = _significant(D1, _jittered_derivatives(circuit, descriptor, candidates, keep, Kc, Jc, dense=dense))
    if shift is not None:
        B = clean(B0 + A @ B1, B0_bound + A_bound @ B1_bound)
        D0 = clean(D0 + Cr @ B1, D0_bound + C_bound @ B1_bound)
    else:
        B = B0
    terms = (D0, D1) if _any(D1) else (D0,)
    return realization, ShiftedModel(A, B, Cr, terms, shift)


def _rate(A) -> float:
    """A rate of the circuit [1/s] that no choice of units changes: the largest sqrt|A_ij A_ji|
    (|A_ii| on the diagonal; each unchanged when the states are rescaled, as a change of units
    does; sqrt(1 / LC) for an LC tank), 1 when A has no such entry.

    A u' term's entry is judged against its output's u term over this rate. Its own bound is no
    judge: a term that cancels to zero inside a block of the solve (two node voltages that move
    together, seen through their difference) comes out as noise next to an equally tiny bound,
    on one side of the cleaning threshold or the other depending on the units.
    """
    if sp.issparse(A):
        pairs = abs(sp.csr_array(A).multiply(sp.csr_array(A).T))
        largest = pairs.max() if pairs.nnz else 0.0
    else:
        largest = np.abs(np.asarray(A) * np.asarray(A).T).max(initial=0.0)
    return float(np.sqrt(largest)) if largest > 0 else 1.0


def _jittered_derivatives(circuit, descriptor, candidates, keep, Kc, Jc, *, dense: bool):
    """The outputs' u' terms solved with jittered charges (``state_solve.jittered``), or None
    where that solve finds a block singular (the terms are then judged by their scale alone)."""
    try:
        solved = solve_state_equations(circuit, descriptor, candidates, keep, Kc, (Jc,), dense=dense, jitter=_JITTER)
    except StructurallySingular:
        return None
    return solved.blocks(solved.Y)[2]


def _significant(value, jittered):
    """The entries of ``value`` that its solve with jittered equations (``state_solve.jittered``)
    reproduces to half of themselves, the others zero (dense or sparse); all of them without one."""
    if jittered is None:
        return value
    if not sp.issparse(value):
        value = np.array(value, dtype=float)
        value[np.abs(np.asarray(jittered) - value) > 0.5 * np.abs(value)] = 0.0
        return value
    value = sp.csr_array(value)
    moved = (abs(sp.csr_array(jittered) - value) - 0.5 * abs(value)) > 0
    significant = sp.csr_array(value - value.multiply(moved))
    significant.eliminate_zeros()
    return significant


def _any(matrix) -> bool:
    return bool(matrix.nnz if sp.issparse(matrix) else np.any(matrix))
