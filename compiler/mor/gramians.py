"""Cholesky factors of a stable model's Gramians, computed without forming the Gramians (Hammarling's method).

The reachability Gramian P of x' = A x + B u solves A P + P A^T + B B^T = 0,
the observability Gramian Q solves A^T Q + Q A + C^T C = 0. Balanced
truncation needs only factors P = Lp Lp^T and Q = Lq Lq^T, and the Hankel
singular values are those of Lq^T Lp. Solving for P and factoring it after
(an eigen- or Cholesky decomposition) loses every direction whose eigenvalue
is below eps times the largest: the solve leaves P an error of eps ||P||, so
a factor read from it is accurate only to sqrt(eps ||P||), and a Hankel
singular value below sqrt(eps) of the largest can come out zero or
negative. Hammarling's method solves for the triangular factor itself, so
the factor's error is eps of its own norm and the small singular values of
Lq^T Lp keep their digits.

The method, on A = Z T Z^H (the complex Schur form, T upper triangular):
with X = Z^H P Z = U U^H and G = Z^H B, peel the last row and column off
T X + X T^H + G G^H = 0. For T = [[T1, t], [0, tau]], U = [[U1, u], [0, nu]]
and G = [[G1], [g]]:

* the (2, 2) entry gives nu = ||g|| / sqrt(-2 Re tau);
* the (1, 2) column gives (T1 + conj(tau) I) u = -(t nu^2 + G1 g^H) / nu,
  a triangular solve;
* the (1, 1) block is the same equation of order n - 1 for U1, with
  G1 - u g / nu in place of G (its G G^H is exactly what the block leaves),

so each column of U costs one triangular solve, O(n^3 / 3) in all after the
Schur form, which both Gramians share (A^T's Schur form is A's conjugated and
reversed). The complex factor Z U is made real by a QR decomposition of its
real and imaginary parts stacked (P = Re(Z U (Z U)^H), as P is real).

References
----------
S. J. Hammarling, "Numerical solution of the stable, non-negative definite
Lyapunov equation", IMA J. Numer. Anal. 2(3), 303-323, 1982.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as la

__all__ = ["gramian_factors"]


def gramian_factors(A: np.ndarray, B: np.ndarray, C: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Real (n, n) factors Lp, Lq of the reachability and observability Gramians of a stable (A, B, C).

    ``Lp Lp^T = P`` and ``Lq Lq^T = Q``, both lower triangular.
    A must have every eigenvalue in the open left half-plane.
    """
    T, Z = la.rsf2csf(*la.schur(A))  # the real Schur form made complex: a third of LAPACK's complex Schur's cost
    reachability = _triangular_factor(T, Z.conj().T @ B)
    # A^T = conj(Z) T^T Z^T, and with the order reversed (J) T^T is upper triangular: J T^H J, vectors Z J
    reverse = slice(None, None, -1)
    observability = _triangular_factor(T.conj().T[reverse, reverse], (Z[:, reverse]).conj().T @ C.T)
    return _real(Z @ reachability), _real(Z[:, reverse] @ observability)


def _triangular_factor(T: np.ndarray, G: np.ndarray) -> np.ndarray:
    """Upper triangular U with U U^H = X, the solution of T X + X T^H + G G^H = 0 (T upper triangular, stable)."""
    n = T.shape[0]
    G = np.array(G, dtype=complex)
    if G.shape[1] > n:  # only G G^H matters: G = R^H Q^H with R (n, n) from the QR decomposition of G^H
        G = la.qr(G.conj().T, mode="r")[0][:n].conj().T
    U = np.zeros((n, n), dtype=complex)
    for k in range(n - 1, -1, -1):
        tau, g = T[k, k], G[k]
        nu = np.linalg.norm(g) / np.sqrt(-2.0 * tau.real)
        U[k, k] = nu
        if k == 0 or nu == 0.0:  # g = 0: the last row and column of X are zero, and so is u
            continue
        shifted = T[:k, :k] + np.conj(tau) * np.eye(k)
        u = la.solve_triangular(shifted, -(T[:k, k] * nu**2 + G[:k] @ g.conj()) / nu)
        U[:k, k] = u
        G[:k] -= np.outer(u, g / nu)
    return U


def _real(L: np.ndarray) -> np.ndarray:
    """A real factor R^T of Re(L L^H) = Re L Re L^T + Im L Im L^T, from the QR decomposition of [Re L, Im L]^T."""
    R = la.qr(np.vstack([L.real.T, L.imag.T]), mode="r")[0]
    return R[: L.shape[0]].T
