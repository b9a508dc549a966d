"""The sparse reduction for large circuits: state equations without a dense matrix anywhere.

With the states z and the inputs u (and u') known, the MNA equations are
linear in the unknowns x and the candidate derivatives w = q':

    A x - P^T M w = -B u         (MNA rows, E x' = P^T M P x')
    P_s x         = z            (a state is its capacitor voltage or inductor current)
    w_e - K_e w_s = J_e u'       (eliminated candidates follow their loop or cutset)

The square sparse system is solved for the sparse right-hand sides by block
triangular back-substitution (``compiler.btf``): its fill is the coupling
the circuit really has, so a ladder's A stays tridiagonal-like and costs
linear time. Loops or cutsets through controlled sources, op-amps and
perfect coupling are left to the dense reduction.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from netlist import elements as el
from netlist.circuit import Circuit
from netlist.signals import parse_signal

from .btf import clean, solve_block_triangular
from .candidates import Candidates
from .derivatives import ShiftedModel
from .descriptor import Descriptor
from .scaling import equilibrate_matrix, scale
from .triplets import csr
from .relations import topological_relations
from .unknowns import Unknowns

__all__ = ["SparseRealization", "reduce_sparse"]


@dataclass(frozen=True, eq=False)
class SparseRealization:
    """The parts of a reduction the compiler reports: the states and q = K z + J[0] u."""

    selected: tuple[int, ...]
    K: sp.csr_array
    J: tuple[sp.csr_array, ...]


def _capacitor_currents(descriptor: Descriptor, circuit: Circuit, candidates: Candidates) -> sp.csr_array:
    """F_w with F x' = F_w w: an output i(C) is C times its candidate's derivative."""
    currents = [(r, signal) for r, signal in enumerate(map(parse_signal, descriptor.outputs)) if signal.kind == "i"]
    position = {e.name.lower(): i for i, e in enumerate(candidates.elements)} if currents else {}
    rows, cols, vals = [], [], []
    for r, signal in currents:
        if signal.a.lower() in position:
            element = circuit.element(signal.a)
            if isinstance(element, el.Capacitor):
                rows.append(r), cols.append(position[signal.a.lower()]), vals.append(element.capacitance)
    return csr(vals, rows, cols, (len(descriptor.outputs), len(candidates)))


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
    N, q, m = descriptor.size, len(candidates), len(descriptor.inputs)
    kept = np.flatnonzero(keep)
    dropped = np.flatnonzero(~keep)
    ns, ne = kept.size, dropped.size
    realization = SparseRealization(tuple(int(i) for i in kept), Kc, (Jc,))
    A_mna, B, C, D, P, M = descriptor.A, descriptor.B, descriptor.C, descriptor.D, candidates.P, candidates.M
    F_w = _capacitor_currents(descriptor, circuit, candidates)
    if N + q <= dense_below:  # scipy.sparse costs more than it saves on small systems
        A_mna, B, C, D, P, M, Kc, Jc, F_w = (x.toarray() for x in (A_mna, B, C, D, P, M, Kc, Jc, F_w))
        eye, zeros, block = np.eye, np.zeros, np.block
    else:
        eye, zeros = functools.partial(sp.eye_array, format="csr"), sp.csr_array
        block = functools.partial(sp.block_array, format="csr")
    eye_q = eye(q)
    system = block(
        [
            [A_mna, -(P.T @ M)],
            [P[kept], zeros((ns, q))],
            [zeros((ne, N)), eye_q[dropped] - Kc[dropped] @ eye_q[kept]],
        ]
    )
    rhs = block(
        [
            [zeros((N, ns)), -B, zeros((N, m))],
            [eye(ns), zeros((ns, m)), zeros((ns, m))],
            [zeros((ne, ns)), zeros((ne, m)), Jc[dropped]],
        ]
    )
    rows, cols = equilibrate_matrix(system)
    solution, bound = solve_block_triangular(scale(system, rows, cols), scale(rhs, rows, None))
    solution, bound = scale(solution, cols, None), scale(bound, cols, None)
    X, W, Xb, Wb = solution[:N], solution[N:], bound[:N], bound[N:]
    z, u, du = slice(0, ns), slice(ns, ns + m), slice(ns + m, ns + 2 * m)
    Yb = abs(C) @ Xb + abs(F_w) @ Wb
    Y = clean(C @ X + F_w @ W, Yb)
    Ws, Wsb = W[kept], Wb[kept]
    A, B0, B1 = Ws[:, z], Ws[:, u], Ws[:, du]
    Cr, D1 = Y[:, z], Y[:, du]
    D0 = clean(Y[:, u] + D, Yb[:, u] + abs(D))
    shift = B1 if _any(B1) else None
    if shift is not None:
        B = clean(B0 + A @ B1, Wsb[:, u] + Wsb[:, z] @ Wsb[:, du])
        D0 = clean(D0 + Cr @ B1, Yb[:, u] + abs(D) + Yb[:, z] @ Wsb[:, du])
    else:
        B = B0
    terms = (D0, D1) if _any(D1) else (D0,)
    return realization, ShiftedModel(A, B, Cr, terms, shift)


def _any(matrix) -> bool:
    return bool(matrix.nnz if sp.issparse(matrix) else np.any(matrix))
