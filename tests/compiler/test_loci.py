"""Bode asymptotes and root loci against their definitions, written beside each check."""

import numpy as np
import pytest

import netc
from netc.compiler.lti.asymptotes import bode_asymptotes
from netc.compiler.lti.root_locus import root_locus
from netc.compiler.lti.transfer import TransferFunction


def test_a_complex_pair_turns_the_slope_by_40_db_a_decade_at_wn():
    wn = 100.0
    h = TransferFunction([], np.roots([1, 0.2 * wn, wn * wn]), wn * wn)  # zeta = 0.1
    magnitude, phase = bode_asymptotes(h, [1.0, wn, 10 * wn, 1e4 * wn])
    np.testing.assert_allclose(magnitude, [0.0, 0.0, -40.0, -160.0], atol=1e-9)
    np.testing.assert_allclose(phase, [0.0, -90.0, -180.0, -180.0], atol=1e-9)  # 0 to -180 over two decades


def test_a_right_half_plane_zero_lags_by_90_degrees_and_a_pole_at_zero_is_minus_20_db_everywhere():
    # (1 - s) / s = -(s - 1) / s: |H| ~ max(w, 1) / w; phase: 180 (sign) + (180 -> 90) - 90
    h = TransferFunction([1.0], [0.0], -1.0)
    magnitude, phase = bode_asymptotes(h, [1e-3, 1.0, 1e3])
    np.testing.assert_allclose(magnitude, [60.0, 0.0, 0.0], atol=1e-9)
    np.testing.assert_allclose(phase, [270.0, 225.0, 180.0], atol=1e-9)


def test_the_locus_of_a_third_order_loop_crosses_the_axis_at_the_routh_gain():
    # 1 + k / (s (s + 1) (s + 2)) = 0: s^3 + 3 s^2 + 2 s + k, on the axis at s = +- j sqrt 2 for k = 6
    gains, poles = root_locus(TransferFunction([], [0.0, -1.0, -2.0], 1.0))
    for k, roots in zip(gains, poles):
        np.testing.assert_allclose(
            np.sort_complex(roots), np.sort_complex(np.roots([1, 3, 2, k])), atol=1e-6 * max(1, k)
        )
    crossing = poles[np.argmin(np.abs(gains - 6.0))]
    assert np.min(np.abs(crossing.real)) < 0.05 * np.sqrt(2) and gains.min() == 0.0 and 1.0 in gains


def test_each_branch_moves_continuously():
    gains, poles = root_locus(TransferFunction([-3.0], [0.0, -1.0, -5.0 + 2j, -5.0 - 2j], 1.0))
    steps = np.abs(np.diff(poles, axis=0))
    scale = np.abs(np.concatenate([poles[0], [-3.0]])).max()
    assert steps.max() < 0.05 * scale  # no branch jumps to another between neighbouring gains


def test_an_improper_loop_gain_has_no_locus():
    with pytest.raises(netc.CircuitError, match="improper"):
        root_locus(TransferFunction([-1.0, -2.0], [-3.0], 1.0))
