"""The Gramians' Cholesky factors (Hammarling's method): equal to scipy's Lyapunov solutions, and holding the small
directions that factoring a solved Gramian loses (against a 50-digit closed form)."""

from __future__ import annotations

import mpmath as mp
import numpy as np
import pytest
import scipy.linalg as la

from netc.compiler.mor.gramians import gramian_factors


@pytest.mark.parametrize(("n", "m", "p"), [(1, 1, 1), (6, 1, 2), (20, 3, 3), (5, 9, 7)])
def test_the_factors_products_solve_the_lyapunov_equations(n, m, p):
    rng = np.random.default_rng(n + m + p)
    A = rng.standard_normal((n, n))
    A -= (np.linalg.eigvals(A).real.max() + 0.5) * np.eye(n)
    B, C = rng.standard_normal((n, m)), rng.standard_normal((p, n))
    Lp, Lq = gramian_factors(A, B, C)
    assert Lp.shape == Lq.shape == (n, n) and Lp.dtype == Lq.dtype == float
    P = la.solve_continuous_lyapunov(A, -B @ B.T)
    Q = la.solve_continuous_lyapunov(A.T, -C.T @ C)
    np.testing.assert_allclose(Lp @ Lp.T, P, atol=1e-13 * np.abs(P).max())
    np.testing.assert_allclose(Lq @ Lq.T, Q, atol=1e-13 * np.abs(Q).max())


def test_the_factors_keep_the_directions_a_solved_gramian_rounds_away():
    # A = -Z diag(1..12) Z^T, B = Z 1, C = B^T: in the eigenbasis P_ij = Q_ij = 1 / (i + j), a Cauchy matrix whose
    # eigenvalues fall to 1.4e-17 of the largest. The square roots of eigh of scipy's solved P have the two smallest
    # 2.5e-3 and 0.23 of themselves off; the factors' singular values are all within 1.2e-8.
    n = 12
    Z = la.qr(np.random.default_rng(0).standard_normal((n, n)))[0]
    A, B = Z @ np.diag(-np.arange(1.0, n + 1)) @ Z.T, Z @ np.ones((n, 1))
    mp.mp.dps = 50
    cauchy = mp.matrix([[mp.mpf(1) / (i + j) for j in range(1, n + 1)] for i in range(1, n + 1)])
    expected = np.sort([float(mp.sqrt(e)) for e in mp.eigsy(cauchy)[0]])[::-1]
    Lp, Lq = gramian_factors(A, B, B.T)
    for factor in (Lp, Lq):
        np.testing.assert_allclose(np.linalg.svd(factor, compute_uv=False), expected, rtol=1e-7)
