"""Step metrics against closed forms of first- and second-order responses, to 1e-9 (the contract asks 1e-6).

Every expected value is written beside its assertion: overshoot
e^(-pi zeta / sqrt(1 - zeta^2)), peak time pi / w_d, the 2 % settling time
as the last crossing of the band (the envelope's extrema are at k pi / w_d),
rise time by root finding on the closed-form y(t), and tau ln 9, tau ln 50
for a first-order lag.
"""

import numpy as np
import pytest
from scipy.optimize import brentq

import netc
from netc.compiler.lti.step_metrics import step_metrics
from netc.compiler.lti.transfer import TransferFunction

RTOL = 1e-9


def second_order(zeta: float, wn: float, gain: float = 1.0) -> TransferFunction:
    return TransferFunction([], np.roots([1.0, 2 * zeta * wn, wn * wn]), gain * wn * wn)


def underdamped(zeta: float, wn: float):
    """The closed-form unit step response of wn^2 / (s^2 + 2 zeta wn s + wn^2), 0 < zeta < 1."""
    wd = wn * np.sqrt(1 - zeta**2)
    return lambda t: 1 - np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta / np.sqrt(1 - zeta**2) * np.sin(wd * t))


def crossing(y, level: float, a: float, b: float) -> float:
    return brentq(lambda t: y(t) - level, a, b, xtol=1e-15, rtol=1e-15)


@pytest.mark.parametrize("zeta", [0.05, 0.2, 0.5, 0.7071, 0.9])
@pytest.mark.parametrize("wn", [1.0, 2 * np.pi * 1e3])
def test_underdamped_second_order_matches_its_closed_form(zeta, wn):
    m = step_metrics(second_order(zeta, wn))
    wd = wn * np.sqrt(1 - zeta**2)
    y = underdamped(zeta, wn)
    assert m.final_value == pytest.approx(1.0, rel=RTOL)
    assert m.overshoot == pytest.approx(np.exp(-np.pi * zeta / np.sqrt(1 - zeta**2)), rel=RTOL)
    assert m.peak_time == pytest.approx(np.pi / wd, rel=RTOL)
    assert m.peak_value == pytest.approx(1 + np.exp(-np.pi * zeta / np.sqrt(1 - zeta**2)), rel=RTOL)
    # y rises monotonically until the first peak at pi / wd: each level is crossed once before it
    rise = crossing(y, 0.9, 0, np.pi / wd) - crossing(y, 0.1, 0, np.pi / wd)
    assert m.rise_time == pytest.approx(rise, rel=RTOL)
    # |y - 1| at the k-th extremum (t = k pi / wd) is exp(-zeta wn k pi / wd): the last above 2 % starts the piece
    k = np.floor(np.log(0.02) / (-zeta * wn * np.pi / wd))
    settling = brentq(lambda t: abs(y(t) - 1) - 0.02, k * np.pi / wd, (k + 1) * np.pi / wd, xtol=1e-15, rtol=1e-15)
    assert m.settling_time == pytest.approx(settling, rel=RTOL)


def test_first_order_lag_rises_in_tau_ln9_and_settles_in_tau_ln50():
    tau = 2.5e-3
    m = step_metrics(TransferFunction([], [-1 / tau], 3.0 / tau))  # 3 / (tau s + 1)
    assert m.final_value == pytest.approx(3.0, rel=RTOL)
    assert m.rise_time == pytest.approx(tau * np.log(9), rel=RTOL)  # 1 - e^-t/tau from 0.1 to 0.9
    assert m.settling_time == pytest.approx(tau * np.log(50), rel=RTOL)  # e^-t/tau = 0.02
    assert m.overshoot == 0 and m.peak_time is None and "no peak" in m.note


def test_critically_damped_response_has_no_peak():
    wn = 4.0
    m = step_metrics(TransferFunction([], [-wn, -wn], wn * wn))
    y = lambda t: 1 - (1 + wn * t) * np.exp(-wn * t)  # noqa: E731
    assert m.overshoot == 0 and m.peak_time is None
    assert m.settling_time == pytest.approx(brentq(lambda t: y(t) - 0.98, 0.1, 10, xtol=1e-15), rel=RTOL)
    assert m.rise_time == pytest.approx(crossing(y, 0.9, 0, 10) - crossing(y, 0.1, 0, 10), rel=RTOL)


def test_an_inverting_response_is_measured_towards_its_final_value():
    zeta, wn = 0.3, 10.0
    plain, inverted = step_metrics(second_order(zeta, wn)), step_metrics(second_order(zeta, wn, gain=-2.0))
    assert inverted.final_value == pytest.approx(-2.0, rel=RTOL)
    for name in ("overshoot", "peak_time", "rise_time", "settling_time"):
        assert getattr(inverted, name) == pytest.approx(getattr(plain, name), rel=RTOL)


def test_a_right_half_plane_zero_undershoots():
    # (1 - s) / (s + 1)^2: y = 1 - e^-t - 2 t e^-t (partial fractions), which dips below 0 first
    m = step_metrics(TransferFunction([1.0], [-1.0, -1.0], -1.0))
    y = lambda t: 1 - np.exp(-t) - 2 * t * np.exp(-t)  # noqa: E731
    t_min = 0.5  # y' = -e^-t + 2 t e^-t = 0
    assert m.undershoot == pytest.approx(-y(t_min), rel=RTOL)
    assert m.rise_time == pytest.approx(crossing(y, 0.9, 1, 20) - crossing(y, 0.1, t_min, 20), rel=RTOL)


def test_a_lead_network_peaks_at_the_step_itself():
    # (s + 1) / (0.1 s + 1): y(0+) = 10, final value 1, overshoot 9 at t = 0
    m = step_metrics(TransferFunction([-1.0], [-10.0], 10.0))
    assert m.final_value == pytest.approx(1.0) and m.peak_time == 0.0
    assert m.overshoot == pytest.approx(9.0, rel=RTOL)
    assert m.rise_time == 0.0  # the jump passes both levels at once
    assert m.settling_time == pytest.approx(0.1 * np.log(9 / 0.02), rel=RTOL)  # 9 e^(-10 t) = 0.02


@pytest.mark.parametrize(
    "poles, why",
    [([0.0, -1.0], "integrator"), ([1.0, -2.0], "Re >= 0"), ([1j, -1j], "Re >= 0")],
)
def test_a_response_without_final_value_has_no_metrics(poles, why):
    m = step_metrics(TransferFunction([], poles, 1.0))
    assert m.final_value is None and m.rise_time is None and m.settling_time is None
    assert why in m.note


def test_a_high_pass_has_a_zero_final_value_and_says_so():
    m = step_metrics(TransferFunction([0.0], [-1.0], 1.0))
    assert m.final_value == 0.0 and m.rise_time is None and "H(0) = 0" in m.note


def test_an_improper_function_is_refused():
    with pytest.raises(netc.CircuitError, match="improper"):
        step_metrics(TransferFunction([-1.0], [], 1.0))


SERIES_RLC = "series rlc\nV1 1 0 DC 0\nR1 1 2 {R}\nL1 2 3 1m\nC1 3 0 1u\n.print tran v(3) i(L1)\n"


def test_a_circuit_model_gives_the_closed_form_of_its_own_zeta_and_wn():
    # v(3)/V1 = 1 / (L C s^2 + R C s + 1): wn = 1/sqrt(L C), zeta = R/2 sqrt(C/L)
    R, L, C = 20.0, 1e-3, 1e-6
    wn, zeta = 1 / np.sqrt(L * C), R / 2 * np.sqrt(C / L)
    metrics = netc.step_metrics(netc.parse(SERIES_RLC.replace("{R}", str(R))), "V1")
    m = metrics["v(3)"]
    assert m.overshoot == pytest.approx(np.exp(-np.pi * zeta / np.sqrt(1 - zeta**2)), rel=RTOL)
    assert m.peak_time == pytest.approx(np.pi / (wn * np.sqrt(1 - zeta**2)), rel=RTOL)
    # i(L1) = C dv/dt: its final value is 0, so it has no rise or settling relative to it
    assert metrics["i(L1)"].final_value == 0.0 and metrics["i(L1)"].rise_time is None


def test_a_model_with_two_inputs_needs_the_source_named():
    ckt = netc.parse("two sources\nV1 1 0 1\nV2 3 0 1\nR1 1 2 1k\nR2 3 2 1k\nC1 2 0 1u\n.print tran v(2)\n")
    with pytest.raises(netc.CircuitError, match="2 inputs"):
        netc.step_metrics(ckt)
    # V2 alone: v(2) = (1/2) (1 - e^(-t/tau)), tau = (R1 || R2) C = 0.5 ms
    m = netc.step_metrics(ckt, "V2")["v(2)"]
    assert m.final_value == pytest.approx(0.5, rel=RTOL)
    assert m.rise_time == pytest.approx(0.5e-3 * np.log(9), rel=RTOL)


def test_a_hidden_unstable_mode_does_not_reach_the_output():
    # a floating RC (states v_C1, v_C2) whose second capacitor the output never sees
    ckt = netc.parse("hidden\nV1 1 0 1\nR1 1 2 1k\nC1 2 0 1u\nC2 3 0 1u\nR3 3 0 -1k\n.print tran v(2)\n")
    m = netc.step_metrics(ckt, "V1")["v(2)"]
    assert m.settling_time == pytest.approx(1e-3 * np.log(50), rel=RTOL)
