"""Singular or only ill-conditioned: elimination that tracks cancellation (``netc.compiler.states.pivots``)."""

import numpy as np
import pytest

from netc.compiler.states.btf import StructurallySingular, _equilibrate_blocks, solve_block_triangular
from netc.compiler.states.pivots import echelon, regular_by_elimination


def _floating_pair(g_small: float, g: float) -> np.ndarray:
    """Nodes a and b joined by g and by a voltage source (current i), each held to ground by g_small:
    rows KCL(a), KCL(b), the source's branch v(a) - v(b) = e; columns v(a), v(b), i.
    KCL(a) + KCL(b) = g_small (v(a) + v(b)) is the only row that sees the common mode: the g entries
    cancel in it exactly."""
    return np.array([[g_small + g, -g, 1.0], [-g, g_small + g, -1.0], [1.0, -1.0, 0.0]])


@pytest.mark.parametrize("units", [1.0, 1e-12, 1e9])
def test_a_conductance_twelve_decades_below_its_neighbour_leaves_a_regular_block(units):
    g_small, g = 1e-15 * units, 3e-3 * units
    K = _floating_pair(g_small, g)
    rows, cols = _equilibrate_blocks(K[None])
    assert np.linalg.cond(K * rows[0][:, None] * cols[0]) > 1e12  # no scaling makes it well-conditioned
    assert regular_by_elimination(K)
    # closed form with e = 1: v(a) + v(b) = 0, v(a) - v(b) = 1; i = -(g_small + g) v(a) + g v(b) = -(g + g_small / 2)
    X, _ = solve_block_triangular(K, np.array([[0.0], [0.0], [1.0]]))
    np.testing.assert_allclose(X[:, 0], [0.5, -0.5, -(g + g_small / 2)], rtol=1e-13, atol=0)


def test_a_determinant_that_cancels_to_rounding_is_singular():
    # det [[0.1, 0.3], [1/3, 1]] = 0.1 - 0.3 / 3 = 0 exactly; in doubles it is rounding of the terms
    K = np.array([[0.1, 0.3], [1 / 3, 1.0]])
    assert not regular_by_elimination(K)
    assert not regular_by_elimination(np.kron(np.diag([1e-9, 1e9]), np.eye(2)) @ np.kron(np.eye(2), K)[:4, :4])


def test_a_block_singular_to_rounding_is_still_refused_by_the_solve():
    # a 3 x 3 block with an exactly dependent row (row 3 = row 1 + row 2 / 3) and a cond of ~1e16
    K = np.array([[1.0, 2.0, 0.5], [0.3, 1.0, 1.0], [1.1, 2.0 + 1 / 3, 0.5 + 1 / 3]])
    assert not regular_by_elimination(K)
    with pytest.raises(StructurallySingular):
        solve_block_triangular(K, np.eye(3))


def test_the_echelon_of_a_floating_capacitor_sums_its_two_node_rows_exactly():
    # rows: KCL of a and b (a capacitor C between them, nothing else on E), a source branch; columns v(a), v(b), i
    C = 1e-12 / 3
    E = np.array([[C, -C, 0.0], [-C, C, 0.0], [0.0, 0.0, 0.0]])
    result = echelon(E, np.abs(E))
    assert result.rank == 1 and result.cols.tolist() == [0]
    assert not result.R[1:].any()  # exactly zero, not rounding
    # closed form: the algebraic rows are KCL(a) + KCL(b) (the pair's cutset) and the source's, untouched
    assert sorted(map(tuple, np.abs(result.T[1:]).tolist())) == [(0.0, 0.0, 1.0), (1.0, 1.0, 0.0)]


def test_the_echelon_keeps_what_a_pair_joined_by_1e10_siemens_leaves_in_its_sum():
    # regression (the dense reduction's SVD): the KCL of two nodes joined by 1e10 S, each with a few mS to
    # ground, has singular values 1e-13 apart, below any normwise rank tolerance, yet it is regular
    g, s0, s1 = 1e10, 2.16e-3, 1.73e-5
    M = np.array([[g + s0, -g], [-g, g + s1]])
    assert np.linalg.svd(M, compute_uv=False)[1] < 1e-12 * g
    result = echelon(M, np.abs(M))
    assert result.rank == 2
    # closed form: the second pivot is det / (g + s0) = (g (s0 + s1) + s0 s1) / (g + s0), the pair's conductance
    # to ground; the stamped g + s0 holds s0 only to eps g, so that is all the second pivot can keep
    second = (g * (s0 + s1) + s0 * s1) / (g + s0)
    assert abs(result.R[1, 1]) == pytest.approx(second, abs=4 * np.spacing(g))
    assert not result.R[1, 0]


def test_a_coupling_of_one_is_rank_one_and_a_coupling_just_below_is_not():
    L1, L2 = 1e-3, 4.7e-9
    for k, rank in ((1.0, 1), (1 - 1e-9, 2)):
        M = k * np.sqrt(L1 * L2)
        E = np.array([[L1, M], [M, L2]])
        assert echelon(E, np.abs(E)).rank == rank, k
