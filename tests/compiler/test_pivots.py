"""Singular or only ill-conditioned: elimination that tracks cancellation (``netc.compiler.states.pivots``)."""

import numpy as np
import pytest

from netc.compiler.states.btf import StructurallySingular, _equilibrate_blocks, solve_block_triangular
from netc.compiler.states.pivots import regular_by_elimination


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
