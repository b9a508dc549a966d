"""Newton refinement of a controllable subspace (``netc.compiler.lti.subspace_refinement``)."""

import numpy as np
import scipy.linalg as la

from netc.compiler.lti.subspace_refinement import refined_basis


def _angle(Q: np.ndarray, exact: np.ndarray) -> float:
    """The sine of the largest principal angle between span(Q) and span(exact)."""
    return float(np.linalg.norm(Q - exact @ (exact.T @ Q), 2))


def test_a_perturbed_basis_is_refined_to_rounding_when_a_hidden_mode_equals_a_kept_one():
    # A = diag(-1, -1, -2, -3), B = e1 + e3: the controllable subspace is span(e1, e3) (modes -1, -2);
    # the second -1 (e2) and -3 (e4) are hidden. A11 and A22 share -1, so the Sylvester equation
    # alone is singular; with X B1 = B2 the least-squares problem has the unique solution.
    rng = np.random.default_rng(5)
    T = la.qr(rng.normal(size=(4, 4)))[0]  # orthogonal: the exact subspace is T[:, [0, 2]]
    A = T @ np.diag([-1.0, -1.0, -2.0, -3.0]) @ T.T
    B = T @ np.array([[1.0], [0.0], [1.0], [0.0]])
    exact = T[:, [0, 2]]
    Q = la.qr(exact + 1e-6 * rng.normal(size=(4, 2)), mode="economic")[0]
    assert _angle(Q, exact) > 1e-7
    refined = refined_basis(A, B, Q)
    np.testing.assert_allclose(refined.T @ refined, np.eye(2), atol=1e-14)
    assert _angle(refined, exact) < 1e-14


def test_the_refinement_does_not_depend_on_the_units_of_the_input():
    # a non-normal A: A = T U T^T with U upper triangular, so span(T e1, T e2) is invariant; B in it
    rng = np.random.default_rng(8)
    T = la.qr(rng.normal(size=(3, 3)))[0]
    A = T @ np.array([[-1.0, 30.0, 0.5], [0.0, -4.0, 20.0], [0.0, 0.0, -2.0]]) @ T.T
    B = T @ np.array([[1.0], [1.0], [0.0]])
    exact = T[:, :2]
    Q = la.qr(exact + 1e-7 * rng.normal(size=(3, 2)), mode="economic")[0]
    for units in (1.0, 1e-13, 1e13):
        assert _angle(refined_basis(A, units * B, Q), exact) < 1e-14
