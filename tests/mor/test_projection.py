"""A small descriptor model in state-space form: algebraic directions eliminated, dissipation kept."""

from __future__ import annotations

import numpy as np
import pytest

from netc.compiler.mor.projection import NotStateSpace, to_state_space
from netc.compiler.mor.response import frequency_response


def _descriptor_response(E, A, B, C, F, D, s):
    return np.array([(C + p * F) @ np.linalg.solve(p * E - A, B) + D for p in s])


def test_an_algebraic_direction_is_eliminated_and_the_response_kept():
    # x1' = -x1 + x2, 0 = x1 - 2 x2 + u: H(s) from both forms at a few points
    E = np.diag([1.0, 0.0])
    A = np.array([[-1.0, 1.0], [1.0, -2.0]])
    B, C, F, D = np.array([[0.0], [1.0]]), np.array([[1.0, 1.0]]), np.zeros((1, 2)), np.zeros((1, 1))
    model = to_state_space(E, A, B, C, F, D)
    assert model.order == 1
    s = np.array([0.0, 0.3j, 2.0 + 1j, 10j])
    expected = _descriptor_response(E, A, B, C, F, D, s)
    np.testing.assert_allclose(frequency_response(model.A, model.B, model.C, model.D, s), expected, atol=1e-14)


def test_derivative_outputs_become_state_terms():
    # y = x' with x' = -3 x + u: H = s / (s + 3) = 1 - 3 / (s + 3)
    E, A, B = np.eye(1) * 2.0, np.array([[-6.0]]), np.array([[2.0]])
    model = to_state_space(E, A, B, np.zeros((1, 1)), np.eye(1), np.zeros((1, 1)))
    s = np.array([0.0, 1j, 5.0])
    np.testing.assert_allclose(frequency_response(model.A, model.B, model.C, model.D, s)[:, 0, 0], s / (s + 3))


def test_a_dissipative_pencil_gives_a_dissipative_state_space_model():
    rng = np.random.default_rng(7)
    M = rng.standard_normal((6, 6))
    E = M @ M.T
    E[:, 0] = E[0, :] = 0.0  # one algebraic direction
    G = rng.standard_normal((6, 6))
    A = -(G @ G.T) + (M - M.T)  # A + A^T <= 0
    B = rng.standard_normal((6, 2))
    model = to_state_space(E, A, B, B.T, np.zeros((2, 6)), np.zeros((2, 2)))
    assert model.order == 5
    assert np.linalg.eigvalsh(model.A + model.A.T).max() <= 1e-10 * np.abs(model.A).max()
    # and its port map is positive real: Re(x^H H(jw) x) >= 0
    H = frequency_response(model.A, model.B, model.port_C, model.port_D, 1j * np.geomspace(1e-3, 1e3, 50))
    assert np.linalg.eigvalsh(H + np.conj(np.swapaxes(H, 1, 2))).min() >= -1e-10


def test_an_impulsive_pencil_is_refused():
    # 0 = x2, 0 = x1 + u: a singular algebraic block (x1 has no equation of its own)
    E = np.zeros((2, 2))
    A = np.array([[0.0, 1.0], [0.0, 0.0]])
    with pytest.raises(NotStateSpace, match="impulsive"):
        to_state_space(E, A, np.array([[0.0], [1.0]]), np.eye(2)[:1], np.zeros((1, 2)), np.zeros((1, 1)))
