"""The block triangular solve of ``netc.compiler.states.btf`` on its own: K X = R for known X, and its cleaning."""

from __future__ import annotations

import mpmath
import numpy as np
import pytest
import scipy.sparse as sp

import netc
from netc.compiler.compile import reduce_circuit
from netc.compiler.mna.assemble import assemble_mna
from netc.compiler.states.btf import StructurallySingular, clean, solve_block_triangular
from netc.compiler.states.candidates import find_candidates
from netc.compiler.states.normal_tree import topological_states
from netc.compiler.states.relations import topological_relations


def _system(rng, blocks: list[int], *, coupling: float = 0.3) -> np.ndarray:
    """A block lower triangular K (diagonal blocks of the given sizes, well conditioned) with its rows
    and columns shuffled, so that the solve has to find the blocks itself."""
    n = sum(blocks)
    K = np.zeros((n, n))
    start = 0
    for size in blocks:
        K[start : start + size, start : start + size] = rng.standard_normal((size, size)) + 4 * np.eye(size)
        K[start + size :, start : start + size] = coupling * rng.standard_normal((n - start - size, size))
        start += size
    rows, cols = rng.permutation(n), rng.permutation(n)
    return K[np.ix_(rows, cols)]


@pytest.mark.parametrize("form", ["dense", "sparse"])
def test_the_solve_gives_the_solution_of_a_shuffled_block_triangular_system(form):
    rng = np.random.default_rng(4)
    K = _system(rng, [1, 3, 1, 2, 5, 1])
    X = rng.standard_normal((K.shape[0], 3))
    R = K @ X
    given = (sp.csr_array(K), sp.csr_array(R)) if form == "sparse" else (K, R)
    solution, bound = solve_block_triangular(*given)
    solution, bound = (m.toarray() if sp.issparse(m) else m for m in (solution, bound))
    np.testing.assert_allclose(solution, X, rtol=1e-12, atol=1e-12)
    assert np.all(bound >= np.abs(solution) * (1 - 1e-12))


def test_a_block_larger_than_the_limit_is_refused_and_one_below_it_solved():
    rng = np.random.default_rng(5)
    K = _system(rng, [6, 2])
    R = K @ np.ones((8, 1))
    with pytest.raises(StructurallySingular, match="6 unknowns are all coupled"):
        solve_block_triangular(K, R, max_block=5)
    np.testing.assert_allclose(solve_block_triangular(K, R, max_block=6)[0], np.ones((8, 1)), rtol=1e-12)


def test_a_numerically_singular_block_is_refused():
    K = np.array([[1.0, 1.0, 0.0], [1.0, 1.0 + 1e-14, 0.0], [0.5, 0.0, 2.0]])  # condition ~4e14 > 1e12
    with pytest.raises(StructurallySingular, match="numerically singular"):
        solve_block_triangular(K, np.eye(3))


def test_sparse_clean_drops_exactly_the_entries_the_dense_one_drops():
    rng = np.random.default_rng(6)
    bound = np.abs(rng.standard_normal((40, 30))) * (rng.random((40, 30)) < 0.3)
    value = bound * rng.choice([1.0, -1.0, 1e-15, -1e-13, 0.0], size=bound.shape)  # either side of 64 eps
    expected = clean(value, bound)
    got = clean(sp.csr_array(value), sp.csr_array(bound))
    np.testing.assert_array_equal(got.toarray(), expected)
    assert got.nnz == np.count_nonzero(expected)  # no explicit zeros left behind


# ============================================================================ decisions and accuracy on circuits

#: a generated circuit (test_unit_invariance, k = 1e6) whose 1 x 1 pivots were judged against the
#: equilibrated system, 1e-7 of it here and 1e-13 once every impedance is scaled by 1e6: the scaled
#: circuit was refused ("numerically singular") and the dense reduction then failed
SHRINKING_PIVOTS = """pivots that shrink with the impedance scale
R1 1 0 4890000.0
R2 0 2 7080000.0
V1 2 0 DC 0.0 AC 1.0
C1 2 0 9.65e-11
C2 0 1 4.27e-07
C3 1 2 6.01e-09
C4 2 0 3.35e-11
L1 0 n1 0.0114
L2 n1 1 1.24e-07
L3 n2 2 4.03e-09
R3 0 n3 1230000.0
L4 n2 n3 0.000571
R4 2 n4 4690000.0
L5 n2 n4 8.39e-09
I1 2 n5 DC 0.000213
L6 n5 1 0.0177
R5 1 n6 96300.0
L7 n6 0 5.11e-08
G1 1 0 2 0 7.62e-05
R6 2 n7 205000.0
L8 n7 0 1.43e-05
VS1 1 n8 DC 0.0
R7 n8 2 2960000.0
F1 1 0 VS1 -0.683
R8 1 n9 195.0
V2 n9 2 DC 0.739
VS2 0 n10 DC 0.0
R9 n10 1 179.0
H1 n11 2 VS2 -1240.0
R10 0 n11 5.12
R11 0 2 780000.0
I2 0 1 DC -0.000223
E1 n12 0 0 2 -0.784
R12 2 n12 8600.0
R13 0 n13 2.69
C5 n13 2 1.09e-08
K1 L4 L2 0.358
K2 L1 L8 -0.175
.end
"""

#: a generated circuit (test_unit_invariance, time scaling): L6 = 1.24 nH coupled to L1 = 229 uH, L3 =
#: 14 nH to L8 = 0.478 H; A[2, 5] moves by 1e-15 when the element values do (a 50-digit solve of the circuit
#: with them perturbed by 1e-15), but the back-substitution lost six digits of it
UNEQUAL_COILS = """coupled coils of very different sizes
R1 0 1 5.22
R2 2 1 52900.0
R3 0 3 63400.0
V1 3 0 DC 0.0 AC 1.0
C1 3 0 6.71e-07
C2 1 0 1.31e-11
C3 0 2 3.57e-08
C4 2 1 1.62e-10
L1 1 n1 0.000229
L2 n1 3 0.00085
L3 n2 3 1.41e-08
R4 1 n3 5.29
L4 n2 n3 7.49e-07
L5 n2 2 0.0124
I1 3 n4 DC 3.23e-05
L6 n4 1 1.24e-09
R5 2 3 34300.0
VS1 2 n5 DC 0.0
R6 n5 3 3540.0
H1 n6 3 VS1 1130.0
R7 2 n6 1660.0
I2 1 0 DC -5.15e-05
R8 0 n7 3520000.0
L7 n7 3 8.93e-05
E1 n8 0 1 0 0.185
R9 3 n8 19.3
VS2 0 n9 DC 0.0
R10 n9 1 6340.0
F1 2 0 VS2 0.244
G1 1 0 3 0 -6.13e-05
R11 2 n10 1910000.0
L8 n10 1 0.478
R12 0 n11 30.7
V2 n11 3 DC -0.806
R13 1 n12 793000.0
C5 n12 2 3.61e-08
K1 L1 L6 -0.725
K2 L8 L3 -0.639
K3 L4 L7 -0.745
K4 L5 L2 0.142
.end
"""


def _scaled(text: str, k: float) -> str:
    """Every impedance times k: R, L, H by k; C, G by 1/k."""
    powers = {"R": 1, "L": 1, "H": 1, "C": -1, "G": -1}
    lines = text.splitlines()
    for i, line in enumerate(lines[1:], start=1):
        fields = line.split()
        kind = fields[0][0].upper() if fields else ""
        if kind in powers and not fields[0].upper().startswith("VS"):
            fields[-1] = repr(float(fields[-1]) * k ** powers[kind])
            lines[i] = " ".join(fields)
    return "\n".join(lines) + "\n"


def test_a_pivot_is_judged_on_its_own_not_on_the_units_of_the_circuit():
    for k in (1.0, 1e6, 1e-6):
        reduced = reduce_circuit(netc.parse(_scaled(SHRINKING_PIVOTS, k)), ["v(1)"], method="sparse")
        assert reduced.states == ("v_C2", "i_L1", "i_L3", "i_L4", "i_L7", "i_L8", "v_C5"), k


def _exact_state_matrix(text: str) -> np.ndarray:
    """A of the circuit from a 50-digit solve of the equations ``netc.compiler.states.state_solve`` writes:
    A x - P^T M T w = 0, P_s x = z (the states' relations T from the topology), w = dz/dt for each z."""
    ckt = netc.parse(text)
    descriptor, index = assemble_mna(ckt, None)
    candidates = find_candidates(index, descriptor.E)
    keep = topological_states(candidates, index)
    T = topological_relations(ckt, candidates, keep, index)[0].toarray()
    kept = np.flatnonzero(keep)
    n, ns = descriptor.size, kept.size
    with mpmath.workdps(50):
        charge = mpmath.matrix((candidates.P.T @ candidates.M).toarray().tolist()) * mpmath.matrix(T.tolist())
        system = mpmath.zeros(n + ns, n + ns)
        for i, j in zip(*np.nonzero(descriptor.A.toarray())):
            system[i, j] = descriptor.A[i, j]
        for i in range(n):
            for j in range(ns):
                system[i, n + j] = -charge[i, j]
        for i, state in enumerate(kept):
            for j in np.flatnonzero(candidates.P[[state]].toarray()):
                system[n + i, j] = candidates.P[state, j]
        rhs = mpmath.zeros(n + ns, ns)
        for i in range(ns):
            rhs[n + i, i] = 1
        solution = mpmath.inverse(system) * rhs
        return np.array([[float(solution[n + i, j]) for j in range(ns)] for i in range(ns)])


def test_the_solve_is_refined_to_working_accuracy_where_the_system_is_worse_conditioned_than_the_answer():
    A = reduce_circuit(netc.parse(UNEQUAL_COILS), []).shifted.A
    exact = _exact_state_matrix(UNEQUAL_COILS)
    error = np.abs(A - exact) / np.abs(exact).max(axis=1, keepdims=True)
    assert error.max() <= 1e-14, error.max()  # was 2.5e-10 at A[2, 5] before the refinement
