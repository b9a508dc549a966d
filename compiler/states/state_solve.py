"""The MNA equations solved once the states and the relations of the other candidates are chosen.

With the states z and the inputs u, u', ... known, the MNA equations are
linear in the unknowns x and the state derivatives w_s = z':

    A x - P^T M T w_s = -B u + sum_k P^T M J[k] u^(k+1)    (MNA rows, E x' = P^T M P x')
    P_s x             = z                                  (a state is its capacitor voltage or inductor current)

where every candidate follows q = T z + sum_k J[k] u^(k) (T: the relations K with the
states' own rows the identity), so that its derivative w = q' = T w_s + sum_k J[k] u^(k+1)
is substituted before the solve. The columns of P^T M T are charges (capacitances
summed around the loops, inductances across the cutsets), which equilibration brings
near 1 whatever the units; the relation rows  w_e - K_e w_s = ...  solved alongside
would put a bare +-1 next to picofarads, and make a capacitor in parallel with
another a diagonal block of condition ~1/C.

The square system is solved for its right-hand sides by block triangular
back-substitution (``netc.compiler.states.btf``) after power-of-two equilibration, exact
to rounding: its fill is the coupling the circuit really has, so a ladder's A
stays tridiagonal-like and costs linear time. Both reductions end here: the
sparse one with topological relations, the dense one with the relations it
computed (``netc.compiler.states.refinement``).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from netc.compiler.mna.descriptor import Descriptor
from netc.compiler.mna.triplets import csr
from netc.netlist import elements as el
from netc.netlist.circuit import Circuit
from netc.netlist.signals import parse_signal

from .btf import clean, solve_block_triangular
from .candidates import Candidates
from .scaling import equilibrate_matrix, scale

__all__ = ["Solved", "jittered", "solve_state_equations"]


@dataclass(frozen=True, eq=False)
class Solved:
    """x, w = q' and y = C x + F x' + D u as matrices over the columns [z, u, u', ..., u^(orders - 1)],
    each with a bound on its entries' magnitudes (entries far below theirs were cancellation noise
    and are zero)."""

    X: np.ndarray | sp.csr_array
    W: np.ndarray | sp.csr_array
    Y: np.ndarray | sp.csr_array
    X_bound: np.ndarray | sp.csr_array
    W_bound: np.ndarray | sp.csr_array
    Y_bound: np.ndarray | sp.csr_array
    states: int
    inputs: int
    orders: int

    def blocks(self, matrix) -> list:
        """The columns of ``matrix`` (one of the above, or rows of one) for z, then u, u', ..."""
        ns, m = self.states, self.inputs
        return [matrix[:, :ns]] + [matrix[:, ns + k * m : ns + (k + 1) * m] for k in range(self.orders)]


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


def jittered(matrix, fraction: float):
    """``matrix`` (dense or sparse) with each entry a times (1 +- fraction), the signs a fixed pseudo-random pattern.

    The charges of the state equations are sums of element values, each known to rounding only (a
    picofarad added to a microfarad around a loop keeps a few of its digits), and some results are
    exactly zero only through identities between such sums (a floating capacitor network holds no
    net charge): in floating point they come out as that rounding times the system's condition,
    which no bound of the back-substitution sees. Solved again with each sum moved by a fraction a
    little above the rounding, such a result moves by more than itself; one the circuit determines
    does not.
    """
    signs = lambda count: np.where(np.random.default_rng(0).random(count) < 0.5, -fraction, fraction)  # noqa: E731
    if sp.issparse(matrix):
        matrix = sp.csr_array(matrix, copy=True)
        matrix.data = matrix.data * (1.0 + signs(matrix.data.size))
        return matrix
    matrix = np.asarray(matrix)
    return matrix * (1.0 + signs(matrix.size).reshape(matrix.shape))


def _dense_block(rows: list[list[np.ndarray]]) -> np.ndarray:
    """np.block for one level of nesting, without its checks (a quarter of the cost)."""
    return np.concatenate([np.concatenate(row, axis=1) for row in rows])


def solve_state_equations(
    circuit: Circuit,
    descriptor: Descriptor,
    candidates: Candidates,
    keep: np.ndarray,
    K,
    J,
    *,
    dense: bool,
    jitter: float = 0.0,
) -> Solved:
    """x, w and y for the states ``keep`` (a mask over the candidates) and the relations
    q = K z + sum_k J[k] u^(k) (K: (q, states), J[k]: (q, inputs), dense or sparse; the states' own
    rows are not used). ``dense`` solves with numpy arrays (small systems, where scipy.sparse costs
    more than it saves), else with sparse matrices.

    ``jitter`` > 0 solves instead a system whose charges (the capacitances summed around the loops,
    the inductances across the cutsets, in the coupling and the input-derivative columns) are each
    perturbed by that fraction of themselves: a result that moves by as much as itself is not
    determined by the circuit at working precision (``jittered``).

    Raises
    ------
    btf.StructurallySingular
        When the system has no block triangular solve (see ``solve_block_triangular``).
    """
    N, q, m = descriptor.size, len(candidates), len(descriptor.inputs)
    kept = np.flatnonzero(keep)
    ns, p, orders = kept.size, len(descriptor.outputs), len(J) + 1
    F_w = _capacitor_currents(descriptor, circuit, candidates)
    matrices = (descriptor.A, descriptor.B, descriptor.C, descriptor.D, candidates.P, candidates.M, F_w, K, *J)
    if dense:
        A_mna, B, C, D, P, M, F_w, K, *J = (x.toarray() if sp.issparse(x) else np.asarray(x) for x in matrices)
        eye, zeros, block = np.eye, np.zeros, _dense_block
    else:
        A_mna, B, C, D, P, M, F_w, K, *J = (sp.csr_array(x) for x in matrices)
        eye, zeros = functools.partial(sp.eye_array, format="csr"), sp.csr_array
        block = functools.partial(sp.block_array, format="csr")
    eliminated = (~np.asarray(keep, bool)).astype(float)

    def only_eliminated(matrix):  # the rows of the eliminated candidates, the others zero
        return matrix * eliminated[:, None] if dense else sp.diags_array(eliminated) @ matrix

    def later(count: int) -> list:  # the columns of u', u'', ... in rows that have none
        return [zeros((count, m))] * (orders - 1)

    T = eye(q)[:, kept] + only_eliminated(K)  # q = T z + sum_k J[k] u^(k), the states' rows exact
    J = [only_eliminated(Jk) for Jk in J]
    charge = P.T @ M  # (N, q): the MNA rows' dynamic part is charge @ w
    coupling = clean(charge @ T, abs(charge) @ abs(T))
    charged = [charge @ Jk for Jk in J]
    if jitter:
        coupling, charged = jittered(coupling, jitter), [jittered(c, jitter) for c in charged]
    system = block([[A_mna, -coupling], [P[kept], zeros((ns, ns))]])
    rhs = block(
        [
            [zeros((N, ns)), -B, *charged],
            [eye(ns), zeros((ns, m)), *later(ns)],
        ]
    )
    rows, cols = equilibrate_matrix(system)
    solution, bound = solve_block_triangular(scale(system, rows, cols), scale(rhs, rows, None))
    solution, bound = scale(solution, cols, None), scale(bound, cols, None)
    X, Xb = solution[:N], bound[:N]
    inputs = block([[zeros((q, ns + m)), *J]])  # w = T w_s + sum_k J[k] u^(k+1)
    Wb = abs(T) @ bound[N:] + abs(inputs)
    W = clean(T @ solution[N:] + inputs, Wb)
    feedthrough = block([[zeros((p, ns)), D, *later(p)]])
    Yb = abs(C) @ Xb + abs(F_w) @ Wb + abs(feedthrough)
    Y = clean(C @ X + F_w @ W + feedthrough, Yb)
    return Solved(X, W, Y, Xb, Wb, Yb, ns, m, orders)
