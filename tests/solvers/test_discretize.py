"""Discretization: the lecture notes' worked examples (derived, not copied) and properties of each method."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from netc.compiler.lti.discrete_tf import discretize_tf, transfer_function
from netc.compiler.lti.discretize import discretize
from netc.compiler.lti.model import StateSpace
from netc.compiler.report import difference_equation
from netc.netlist.diagnostics import CircuitError
from netc.solvers.responses import step_response

LEAD = ([10.0, 5.0], [1.0, 0.1])  # G(s) = 10 (s + 0.5) / (s + 0.1), seed 002 example 2.2


def test_phase_lead_forward_euler():
    # s = z - 1:  10 (z - 0.5) / (z - 0.9)  (the notes print this under "diferenca posterior": labels swapped)
    num, den = discretize_tf(*LEAD, 1.0, "forward_euler")
    np.testing.assert_allclose(num, [10, -5])
    np.testing.assert_allclose(den, [1, -0.9])


def test_phase_lead_backward_euler():
    # s = (z - 1)/z:  10 (1.5 z - 1) / (1.1 z - 1) = (13.6364 z - 9.0909) / (z - 0.909091)
    num, den = discretize_tf(*LEAD, 1.0, "backward_euler")
    np.testing.assert_allclose(num, [15 / 1.1, -10 / 1.1])
    np.testing.assert_allclose(den, [1, -1 / 1.1])


def test_phase_lead_tustin():
    # s = 2 (z - 1)/(z + 1):  10 (2.5 z - 1.5) / (2.1 z - 1.9)
    num, den = discretize_tf(*LEAD, 1.0, "tustin")
    np.testing.assert_allclose(num, [25 / 2.1, -15 / 2.1])
    np.testing.assert_allclose(den, [1, -1.9 / 2.1])


def test_phase_lead_matched():
    # zero e^-0.5, pole e^-0.1, K (1 - e^-0.5)/(1 - e^-0.1) = G(0) = 50; the notes' 0.904963 is a typo of e^-0.1
    num, den = discretize_tf(*LEAD, 1.0, "matched")
    k = 50 * (1 - math.exp(-0.1)) / (1 - math.exp(-0.5))
    np.testing.assert_allclose(num, [k, -k * math.exp(-0.5)])
    np.testing.assert_allclose(den, [1, -math.exp(-0.1)])
    assert k == pytest.approx(12.0928, abs=1e-4)


def test_phase_lead_zoh():
    # G = 10 + 4/(s + 0.1):  10 + 40 (1 - e^-0.1)/(z - e^-0.1) = (10 z + 40 - 50 e^-0.1)/(z - e^-0.1)
    num, den = discretize_tf(*LEAD, 1.0, "zoh")
    np.testing.assert_allclose(num, [10, 40 - 50 * math.exp(-0.1)])
    np.testing.assert_allclose(den, [1, -math.exp(-0.1)])


def test_phase_lead_difference_equations_as_the_notes_write_them():
    # the notes round to 6 digits (0.904762, 11.9048, 7.14286); reports keep 10.
    # Tustin: s = 2 (z - 1)/(z + 1) gives (25 z - 15)/(2.1 z - 1.9), divided by 2.1
    text = difference_equation(*discretize_tf(*LEAD, 1.0, "tustin"), output="u", input="e")
    assert text == "u[k] = 0.9047619048 u[k-1] + 11.9047619 e[k] - 7.142857143 e[k-1]"
    # ZOH: 10 z + 40 - 50 e^-0.1 over z - e^-0.1, e^-0.1 = 0.904837418036
    text = difference_equation(*discretize_tf(*LEAD, 1.0, "zoh"), output="u", input="e")
    assert text == "u[k] = 0.904837418 u[k-1] + 10 e[k] - 5.241870902 e[k-1]"


def second_order():
    # seed 002 example 2.3: y'' + 3 y' + 2 y = u, x = (y, y')
    return StateSpace([[0, 1], [-2, -3]], [[0], [1]], [[1, 0]], [[0]], states=["x1", "x2"], inputs=["u"], outputs=["y"])


def test_zoh_of_the_notes_second_order_system():
    # Phi(T) = [[2e^-T - e^-2T, e^-T - e^-2T], [-2e^-T + 2e^-2T, -e^-T + 2e^-2T]] (the notes' Phi_11 has a typo)
    # H = [1/2 - e^-T + e^-2T/2, e^-T - e^-2T]
    d = discretize(second_order(), 1.0, "zoh")
    e1, e2 = math.exp(-1), math.exp(-2)
    np.testing.assert_allclose(d.Ad, [[2 * e1 - e2, e1 - e2], [-2 * e1 + 2 * e2, -e1 + 2 * e2]], rtol=1e-12)
    np.testing.assert_allclose(d.Bd, [[0.5 - e1 + e2 / 2], [e1 - e2]], rtol=1e-12)
    np.testing.assert_allclose(d.Ad, [[0.6004, 0.2325], [-0.4651, -0.0972]], atol=5e-5)
    np.testing.assert_allclose(d.Bd, [[0.1998], [0.2325]], atol=5e-5)
    assert d.states == ("x1", "x2") and d.ts == 1.0 and d.method == "zoh"


def test_impulse_invariance_scales_by_T_and_keeps_D():
    # G = 1/(s + 1) + 2: g(t) = e^-t + 2 delta(t) -> g_d[0] = T + 2, g_d[k] = T e^-kT
    T = 0.1
    num, den = discretize_tf([2, 3], [1, 1], T, "impulse")
    np.testing.assert_allclose(den, [1, -math.exp(-T)])
    # G_d = (T + 2) + T e^-T z^-1 + ... = T z / (z - e^-T) + 2
    np.testing.assert_allclose(num, [T + 2, -2 * math.exp(-T)])


def test_matched_maps_zeros_at_infinity_to_minus_one():
    num, den = discretize_tf([1], [1, 3, 2], 0.5, "matched")
    roots = np.roots(num)
    np.testing.assert_allclose(roots, [-1, -1])
    np.testing.assert_allclose(np.polyval(num, 1) / np.polyval(den, 1), 0.5)  # DC gain G(0) = 1/2


def test_matched_with_an_integrator_matches_the_low_frequency_asymptote():
    num, den = discretize_tf([1], [1, 0], 1.0, "matched")
    np.testing.assert_allclose(num, [0.5, 0.5])  # T/2 (z + 1)/(z - 1): the trapezoidal integrator
    np.testing.assert_allclose(den, [1, -1])


def test_tustin_prewarp_makes_the_response_exact_at_that_frequency():
    w0, T = 3.0, 0.5
    num, den = discretize_tf([1], [1, 1], T, "tustin", prewarp=w0)
    z = np.exp(1j * w0 * T)
    np.testing.assert_allclose(np.polyval(num, z) / np.polyval(den, z), 1 / (1j * w0 + 1), rtol=1e-12)


def test_prewarp_only_with_tustin_and_below_nyquist():
    with pytest.raises(CircuitError):
        discretize_tf([1], [1, 1], 1.0, "zoh", prewarp=1.0)
    with pytest.raises(CircuitError):
        discretize_tf([1], [1, 1], 1.0, "tustin", prewarp=4.0)
    with pytest.raises(CircuitError):
        discretize_tf([1], [1, 1], 1.0, "wavelet")


def test_improper_transfer_functions_are_refused():
    with pytest.raises(CircuitError):
        discretize_tf([1, 0, 0], [1, 1], 1.0, "zoh")


def stable_models():
    """Small random stable SISO models: A = Q (-diag) Q^T + skew part, scaled."""

    @st.composite
    def build(draw):
        n = draw(st.integers(1, 4))
        seed = draw(st.integers(0, 2**31 - 1))
        rng = np.random.default_rng(seed)
        M = rng.standard_normal((n, n))
        A = -(M @ M.T) - 0.2 * np.eye(n) + (M - M.T)
        B, C, D = rng.standard_normal((n, 1)), rng.standard_normal((1, n)), rng.standard_normal((1, 1))
        names = [f"x{i}" for i in range(n)]
        return StateSpace(A, B, C, D, states=names, inputs=["u"], outputs=["y"])

    return build()


@given(stable_models(), st.floats(0.01, 2.0))
def test_zoh_step_response_equals_the_continuous_one_at_the_samples(model, T):
    d = discretize(model, T, "zoh")
    k = 20
    x = np.zeros(d.Ad.shape[0])
    discrete = []
    for _ in range(k + 1):
        discrete.append((d.Cd @ x + d.Dd[:, 0])[0])
        x = d.Ad @ x + d.Bd[:, 0]
    t, y = step_response(model, tstep=T, tstop=k * T)
    np.testing.assert_allclose(discrete, y["y"], rtol=1e-9, atol=1e-9 * max(1.0, np.abs(y["y"]).max()))


@given(stable_models(), st.floats(0.001, 100.0))
def test_tustin_of_a_stable_model_is_stable(model, T):
    d = discretize(model, T, "tustin")
    assert np.abs(np.linalg.eigvals(d.Ad)).max() < 1.0


@given(
    stable_models(), st.floats(0.01, 2.0), st.sampled_from(["zoh", "foh", "tustin", "forward_euler", "backward_euler"])
)
@settings(max_examples=30)
def test_state_space_and_transfer_function_paths_agree(model, T, method):
    d = discretize(model, T, method)
    num, den = transfer_function(d.Ad, d.Bd, d.Cd, d.Dd)
    z = np.exp(1j * np.linspace(0.1, 3.0, 5))
    G = [np.polyval(num, zk) / np.polyval(den, zk) for zk in z]
    expected = [d.Dd[0, 0] + (d.Cd @ np.linalg.solve(zk * np.eye(d.Ad.shape[0]) - d.Ad, d.Bd))[0, 0] for zk in z]
    np.testing.assert_allclose(G, expected, rtol=1e-7, atol=1e-9)


def test_matched_on_a_multi_input_model_asks_for_one_channel():
    model = StateSpace([[-1.0]], [[1.0, 2.0]], [[1.0]], [[0.0, 0.0]], states=["x"], inputs=["a", "b"], outputs=["y"])
    with pytest.raises(CircuitError, match="one input and one output"):
        discretize(model, 0.1, "matched")


def test_difference_equation_omits_zero_terms_and_writes_unit_coefficients_bare():
    assert difference_equation([0, 1], [1, -1]) == "y[k] = y[k-1] + u[k-1]"
    assert difference_equation([0.5, 0.5], [1, -1], output="v", input="e") == "v[k] = v[k-1] + 0.5 e[k] + 0.5 e[k-1]"
    assert difference_equation([0], [1]) == "y[k] = 0"
