"""The fixed-order refactorization (`netc.solvers.newton.refactor`) against dense LAPACK and its own symbolic
pattern, on random circuit-like sparse matrices (a ladder with random couplings, a supply row and column)."""

from __future__ import annotations

import numpy as np
import pytest

from netc.compiler.nonlinear.pattern import Pattern
from netc.solvers.fill import fill_pattern
from netc.solvers.newton.refactor import Refactor, factor_solve


def _circuit_pattern(n: int, rng) -> Pattern:
    extra = rng.integers(0, n, size=(2, n // 3))
    supply = np.zeros(n, dtype=np.int64)  # unknown 0 touches every row and column, as a supply node does
    rows = np.concatenate([np.arange(n), np.arange(n - 1), np.arange(1, n), extra[0], supply, np.arange(n)])
    cols = np.concatenate([np.arange(n), np.arange(1, n), np.arange(n - 1), extra[1], np.arange(n), supply])
    return Pattern(n, rows, cols)


def _data(pattern: Pattern, rng) -> np.ndarray:
    data = rng.standard_normal(pattern.count)
    data[pattern.rows == pattern.cols] += 8.0 * np.sign(data[pattern.rows == pattern.cols])  # well conditioned
    return data


@pytest.mark.parametrize("n", [1, 3, 30, 200, 600])
def test_refactoring_in_the_first_matrix_order_solves_later_matrices_as_lapack(n):
    rng = np.random.default_rng(n)
    pattern = _circuit_pattern(n, rng)
    order = Refactor.ordered(pattern, _data(pattern, rng))
    assert order is not None
    for _ in range(3):  # later matrices on the same pattern, other values
        data, rhs = _data(pattern, rng), rng.standard_normal(n)
        matrix = np.zeros((n, n))
        matrix[pattern.rows, pattern.cols] = data
        x, solved = factor_solve(order.arrays, data, rhs)
        assert solved
        assert np.allclose(x, np.linalg.solve(matrix, rhs), rtol=1e-10, atol=1e-12)


def test_the_symbolic_pattern_is_the_fill_of_elimination_without_pivoting():
    rng = np.random.default_rng(7)
    n = 25
    dense = rng.random((n, n)) < 0.12
    np.fill_diagonal(dense, True)
    indptr = np.concatenate([[0], np.cumsum(dense.sum(axis=1))]).astype(np.int64)
    cols = np.concatenate([np.flatnonzero(row) for row in dense]).astype(np.int64)
    lu_indptr, lu_cols, diagonal = fill_pattern(n, indptr, cols)
    filled = dense.copy()  # the closed form: eliminating k fills (i, j) where (i, k) and (k, j) are filled, i, j > k
    for k in range(n):
        below, right = np.flatnonzero(filled[k + 1 :, k]) + k + 1, np.flatnonzero(filled[k, k + 1 :]) + k + 1
        filled[np.ix_(below, right)] = True
    for i in range(n):
        row = lu_cols[lu_indptr[i] : lu_indptr[i + 1]]
        assert np.array_equal(row, np.flatnonzero(filled[i])) and lu_cols[diagonal[i]] == i


def test_a_pivot_the_order_cannot_take_is_reported_not_used():
    pattern = Pattern(2, np.array([0, 1, 0, 1]), np.array([0, 0, 1, 1]))
    order = Refactor.ordered(pattern, np.array([4.0, 1.0, 1.0, 3.0]))  # diagonally dominant: no row exchange
    x, solved = factor_solve(order.arrays, np.array([4.0, 1.0, 1.0, 3.0]), np.array([5.0, 4.0]))
    assert solved and np.allclose(x, [1.0, 1.0])
    for data in ([0.0, 1.0, 1.0, 0.0], [1e-9, 1.0, 1.0, 1e-9], [np.nan, 1.0, 1.0, 3.0]):  # zero, tiny, nan pivot
        _, solved = factor_solve(order.arrays, np.array(data), np.array([1.0, 1.0]))
        assert not solved
    assert Refactor.ordered(pattern, np.array([1.0, 1.0, 1.0, 1.0])) is None  # singular: no order
