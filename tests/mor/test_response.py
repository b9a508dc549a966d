"""The modal frequency response of small dense models: which modes it counts, against dense solves."""

from __future__ import annotations

import numpy as np

from netc.compiler.mor.response import frequency_response


def _solved(A, B, C, D, s):
    return np.array([C @ np.linalg.solve(x * np.eye(A.shape[0]) - A, B) + D for x in s])


def test_a_slow_mode_with_a_small_residue_beside_fast_ones_is_counted():
    # residues 1e8 at -1e8 and 1e-10 at -100 rad/s: the slow mode's residue is 1e-18 of the fast one's, but it is
    # 1e-12 of the response at DC (balanced coordinates of BUGS.md #17's circuit had one such, 8e-13 at DC)
    A = np.diag([-1e8, -100.0])
    B, C, D = np.array([[1e4], [1e-5]]), np.array([[1e4, 1e-5]]), np.zeros((1, 1))
    s = 1j * np.array([0.0, 1.0, 1e2, 1e4])
    np.testing.assert_allclose(frequency_response(A, B, C, D, s), _solved(A, B, C, D, s), rtol=1e-14)


def test_a_mode_with_no_residue_adds_nothing_even_at_its_own_pole():
    A = np.diag([-1.0, 0.0])  # the integrator at 0 is unreachable
    B, C, D = np.array([[1.0], [0.0]]), np.array([[1.0, 1.0]]), np.zeros((1, 1))
    H = frequency_response(A, B, C, D, np.array([0.0, 10j]))
    np.testing.assert_allclose(H[:, 0, 0], [1.0, 1 / (1 + 10j)], rtol=1e-15)
