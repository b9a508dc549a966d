"""The matched pole-zero map of a model maps the model's H(s) in lowest terms (the one SISO algorithm)."""

import math
from pathlib import Path

import numpy as np
import pytest

import netc

SAMPLES = Path(__file__).resolve().parents[2] / "samples"


def test_matched_discretization_of_a_model_with_a_hidden_mode_is_first_order():
    # Regression: the matched map took the model's zeros from the Rosenbrock pencil and its poles from A,
    # so the hidden mode -2 (uncontrollable, cancelled by a zero at -2) came back as a second state.
    # H = 0.5 s/(s + 1): the zero 0 maps to 1, the pole -1 to e^-T; r = 1 zero at the origin, and
    # s^-1 H(s) -> 0.5 at s -> 0 matches T K/(1 - e^-T), so K = 0.5 (1 - e^-T)/T.
    T = 1e-3
    d = netc.discretize(netc.load(SAMPLES / "s1_ex1_11_rrlc_cancellation.cir"), T, "matched")
    K, a = 0.5 * (1 - math.exp(-T)) / T, math.exp(-T)
    assert d.Ad.shape == (1, 1) and d.Ad[0, 0] == pytest.approx(a, rel=1e-12)
    # G_d(z) = K (z - 1)/(z - a) = K + K (a - 1)/(z - a)
    assert d.Dd[0, 0] == pytest.approx(K, rel=1e-12)
    assert (d.Cd @ d.Bd)[0, 0] == pytest.approx(K * (a - 1), rel=1e-9)
    np.testing.assert_allclose(netc.compile(netc.load(SAMPLES / "s1_ex1_11_rrlc_cancellation.cir")).A.shape, (2, 2))
