"""The choice between dense elimination and a fixed-order refactorization (`Refactor.beats_dense`), and the
solve in that order (`LinearSolver` with ``fixed_order``) against numpy's dense solve."""

from __future__ import annotations

import numpy as np

from netc.compiler.nonlinear.pattern import Pattern
from netc.solvers.newton.linear import LinearSolver
from netc.solvers.newton.refactor import Refactor


def _tridiagonal(n: int) -> Pattern:
    k = np.arange(n)
    rows = np.concatenate([k, k[1:], k[:-1]])
    cols = np.concatenate([k, k[:-1], k[1:]])
    return Pattern(n, rows, cols)


def _data(pattern: Pattern, seed: int = 0) -> np.ndarray:
    """Diagonally dominant values on ``pattern`` (every pivot of the natural order is safe)."""
    data = np.random.default_rng(seed).uniform(-1, 1, pattern.count)
    data[pattern.rows == pattern.cols] = 4.0 * pattern.size
    return data


def test_a_chain_refactors_and_a_full_matrix_eliminates_dense():
    chain = _tridiagonal(50)
    order = Refactor.ordered(chain, _data(chain))
    # a tridiagonal matrix has no fill: L and U hold its 3 n - 2 entries, against dense elimination's n^2
    assert order.fill == 3 * 50 - 2 and order.beats_dense()
    full = Pattern(12, np.repeat(np.arange(12), 12), np.tile(np.arange(12), 12))
    assert not Refactor.ordered(full, _data(full)).beats_dense()


def test_the_fixed_order_solves_as_numpy_does_and_is_found_once(monkeypatch):
    chain = _tridiagonal(40)
    solver = LinearSolver(chain, fixed_order=True)
    calls = []
    ordered = Refactor.ordered.__func__
    monkeypatch.setattr(Refactor, "ordered", classmethod(lambda cls, p, d: calls.append(1) or ordered(cls, p, d)))
    for seed in range(3):
        data, rhs = _data(chain, seed), np.arange(40.0)
        dense = np.zeros((40, 40))
        dense[chain.rows, chain.cols] = data
        assert np.allclose(solver.solve(data, rhs), np.linalg.solve(dense, rhs), rtol=1e-12, atol=0)
    assert len(calls) == 1 and solver.fixed_order(data) is not None


def test_without_fixed_order_a_dense_pattern_is_eliminated_dense():
    chain = _tridiagonal(40)
    assert LinearSolver(chain).fixed_order(_data(chain)) is None
