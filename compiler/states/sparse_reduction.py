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

from .btf import clean
from .candidates import Candidates
from .derivatives import ShiftedModel
from .relations import topological_relations
from .state_solve import solve_state_equations

__all__ = ["SparseRealization", "reduce_sparse"]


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
    if shift is not None:
        B = clean(B0 + A @ B1, B0_bound + A_bound @ B1_bound)
        D0 = clean(D0 + Cr @ B1, D0_bound + C_bound @ B1_bound)
    else:
        B = B0
    terms = (D0, D1) if _any(D1) else (D0,)
    return realization, ShiftedModel(A, B, Cr, terms, shift)


def _any(matrix) -> bool:
    return bool(matrix.nnz if sp.issparse(matrix) else np.any(matrix))
