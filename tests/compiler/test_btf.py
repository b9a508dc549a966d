"""The block triangular solve of ``netc.compiler.states.btf`` on its own: K X = R for known X, and its cleaning."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from netc.compiler.states.btf import StructurallySingular, clean, solve_block_triangular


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
    value = bound * rng.choice([1.0, -1.0, 1e-13, -1e-11, 0.0], size=bound.shape)
    expected = clean(value, bound)
    got = clean(sp.csr_array(value), sp.csr_array(bound))
    np.testing.assert_array_equal(got.toarray(), expected)
    assert got.nnz == np.count_nonzero(expected)  # no explicit zeros left behind
