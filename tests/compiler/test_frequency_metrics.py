"""Frequency metrics against closed forms of first- and second-order responses and of loop gains, to 1e-9.

The expected values: the -3 dB edge 1/(2 pi tau) of a first-order lag or
lead; the resonance w_r = w_n sqrt(1 - 2 zeta^2) of a second-order low-pass,
its peak 1 / (2 zeta sqrt(1 - zeta^2)) and -3 dB edge
w_n sqrt(1 - 2 zeta^2 + sqrt(4 zeta^4 - 4 zeta^2 + 2)); a band-pass's edges
w_n (sqrt(1 + 1/(4Q^2)) -+ 1/(2Q)); the margins of K / (s (s + 1) (s + 2)),
whose phase crosses -180 deg at w = sqrt 2 where |L| = K/6.
"""

import numpy as np
import pytest
from scipy.optimize import brentq

import netc
from netc.compiler.lti.frequency_metrics import frequency_metrics
from netc.compiler.lti.transfer import TransferFunction

RTOL = 1e-9
HZ = 1 / (2 * np.pi)


def lowpass2(zeta: float, wn: float) -> TransferFunction:
    return TransferFunction([], np.roots([1.0, 2 * zeta * wn, wn * wn]), wn * wn)


@pytest.mark.parametrize("tau", [1e-6, 1e-3, 2.0])
def test_first_order_edges_are_at_one_over_two_pi_tau(tau):
    low = frequency_metrics(TransferFunction([], [-1 / tau], 1 / tau))  # 1 / (tau s + 1)
    assert (low.band, low.dc_gain_db, low.peak_hz) == ("low-pass", pytest.approx(0.0, abs=1e-12), 0.0)
    assert low.bandwidth_hz == pytest.approx(HZ / tau, rel=RTOL)
    assert low.high_edge_hz == low.bandwidth_hz and low.low_edge_hz is None
    high = frequency_metrics(TransferFunction([0.0], [-1 / tau], 1.0))  # tau s / (tau s + 1)
    assert high.band == "high-pass" and high.bandwidth_hz is None and high.peak_hz == np.inf
    assert high.low_edge_hz == pytest.approx(HZ / tau, rel=RTOL)


@pytest.mark.parametrize("zeta", [0.01, 0.1, 0.3, 0.6])
def test_a_resonant_low_pass_peaks_at_wn_sqrt_1_minus_2_zeta_squared(zeta):
    wn = 2 * np.pi * 1e3
    m = frequency_metrics(lowpass2(zeta, wn))
    wr = wn * np.sqrt(1 - 2 * zeta**2)
    assert m.band == "low-pass"
    assert m.peak_hz == pytest.approx(wr * HZ, rel=RTOL)
    assert m.resonance_hz == pytest.approx(wr * HZ, rel=RTOL)
    assert m.peak_db == pytest.approx(20 * np.log10(1 / (2 * zeta * np.sqrt(1 - zeta**2))), rel=RTOL)
    assert m.q == pytest.approx(1 / (2 * zeta), rel=RTOL)
    assert m.natural_hz == pytest.approx(wn * HZ, rel=RTOL) and m.damping_ratio == pytest.approx(zeta, rel=RTOL)
    edge = wn * np.sqrt(1 - 2 * zeta**2 + np.sqrt(4 * zeta**4 - 4 * zeta**2 + 2))
    assert m.bandwidth_hz == pytest.approx(edge * HZ, rel=RTOL)


def test_a_well_damped_low_pass_has_no_resonance_but_keeps_its_q():
    m = frequency_metrics(lowpass2(0.8, 10.0))  # zeta > 1/sqrt 2: |H| falls from w = 0
    assert m.peak_hz == 0.0 and m.resonance_hz is None and m.q == pytest.approx(1 / 1.6, rel=RTOL)


@pytest.mark.parametrize("q", [0.7, 5.0, 100.0])
def test_band_pass_edges_and_bandwidth(q):
    wn = 2 * np.pi * 50e3
    m = frequency_metrics(TransferFunction([0.0], np.roots([1, wn / q, wn * wn]), wn / q))  # (wn/Q) s / (...)
    assert m.band == "band-pass" and m.peak_db == pytest.approx(0.0, abs=1e-9)
    assert m.peak_hz == pytest.approx(wn * HZ, rel=RTOL) and m.resonance_hz == pytest.approx(wn * HZ, rel=RTOL)
    root = np.sqrt(1 + 1 / (4 * q * q))
    assert m.low_edge_hz == pytest.approx(wn * (root - 1 / (2 * q)) * HZ, rel=RTOL)
    assert m.high_edge_hz == pytest.approx(wn * (root + 1 / (2 * q)) * HZ, rel=RTOL)
    assert m.bandwidth_hz == pytest.approx(wn / q * HZ, rel=RTOL)


def test_a_notch_is_a_band_stop_with_the_band_pass_edges():
    wn, q = 100.0, 2.0  # (s^2 + wn^2) / (s^2 + wn/Q s + wn^2) = 1 - band-pass: |H|^2 = 1/2 where the band-pass's is
    m = frequency_metrics(TransferFunction([1j * wn, -1j * wn], np.roots([1, wn / q, wn * wn]), 1.0))
    root = np.sqrt(1 + 1 / (4 * q * q))
    assert m.band == "band-stop"
    assert m.low_edge_hz == pytest.approx(wn * (root - 1 / (2 * q)) * HZ, rel=RTOL)
    assert m.high_edge_hz == pytest.approx(wn * (root + 1 / (2 * q)) * HZ, rel=RTOL)


def test_an_all_pass_is_flat():
    m = frequency_metrics(TransferFunction([1.0], [-1.0], -1.0))  # (1 - s) / (1 + s)
    assert m.band == "flat" and m.bandwidth_hz is None and m.peak_db == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("k", [0.5, 2.0, 5.0, 12.0])
def test_margins_of_k_over_s_s_plus_1_s_plus_2(k):
    m = frequency_metrics(TransferFunction([], [0.0, -1.0, -2.0], k), loop=True)
    # phase = -90 - atan(w) - atan(w/2) = -180 where w * w/2 = 1, and |L(j sqrt 2)| = k / 6
    assert m.phase_crossover_hz == pytest.approx(np.sqrt(2) * HZ, rel=RTOL)
    assert m.gain_margin_db == pytest.approx(20 * np.log10(6 / k), rel=RTOL)
    wg = brentq(lambda w: k / (w * np.sqrt(1 + w * w) * np.sqrt(4 + w * w)) - 1, 1e-6, 100, xtol=1e-15, rtol=1e-15)
    assert m.gain_crossover_hz == pytest.approx(wg * HZ, rel=RTOL)
    pm = 90 - np.degrees(np.arctan(wg)) - np.degrees(np.arctan(wg / 2))
    assert m.phase_margin_deg == pytest.approx(pm, rel=RTOL)
    assert m.closed_loop_stable is (k < 6)  # Routh: s^3 + 3 s^2 + 2 s + k is stable for k < 6
    assert m.band == "none" and "pole at s = 0" in m.note


def test_a_first_order_loop_never_reaches_minus_180():
    m = frequency_metrics(TransferFunction([], [-1.0], 10.0), loop=True)
    # |L| = 1 at w = sqrt(99): phase -atan(sqrt 99); no phase crossover, an infinite gain margin
    assert m.gain_margin_db is None and m.phase_crossover_hz is None
    assert m.phase_margin_deg == pytest.approx(180 - np.degrees(np.arctan(np.sqrt(99))), rel=RTOL)
    assert m.closed_loop_stable is True


def test_without_loop_the_json_has_no_margins():
    data = frequency_metrics(lowpass2(0.5, 1.0)).to_json()
    assert {"bandwidth_hz", "peak_db", "peak_hz"} <= set(data) and "gain_margin_db" not in data


RLC_BANDPASS = "series rlc band-pass\nV1 1 0 AC 1\nL1 1 2 10m\nC1 2 3 1u\nR1 3 0 {R}\n"


def test_a_circuit_band_pass_has_its_closed_form_q():
    # v(3)/V1 = (R/L) s / (s^2 + (R/L) s + 1/(L C)): wn = 1/sqrt(L C), Q = wn L / R
    R, L, C = 20.0, 10e-3, 1e-6
    m = netc.frequency_metrics(netc.parse(RLC_BANDPASS.replace("{R}", str(R))), ["v(3)"])["v(3)"]
    wn = 1 / np.sqrt(L * C)
    assert m.band == "band-pass"
    assert m.q == pytest.approx(wn * L / R, rel=RTOL) and m.bandwidth_hz == pytest.approx(R / L * HZ, rel=RTOL)


def test_the_ac_magnitude_scales_the_response_and_a_complex_phasor_is_refused():
    twice = netc.frequency_metrics(netc.parse("rc\nV1 1 0 AC 2\nR1 1 2 1k\nC1 2 0 1u\n"), ["v(2)"])["v(2)"]
    assert twice.dc_gain_db == pytest.approx(20 * np.log10(2), rel=RTOL)
    skew = netc.parse("rc\nV1 1 0 AC 1 45\nR1 1 2 1k\nC1 2 0 1u\n")
    with pytest.raises(netc.CircuitError, match="phase other than 0 or 180"):
        netc.frequency_metrics(skew, ["v(2)"])
