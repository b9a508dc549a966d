"""Source waveforms: ngspice's defaults and formulas, corners, and the interval data the integrators use."""

import math

import numpy as np
import pytest

from netc.netlist.diagnostics import CircuitError
from netc.netlist.elements import CurrentSource, VoltageSource
from netc.netlist.waveforms import Exponential, PiecewiseLinear, Pulse, Sine
from netc.solvers.waveforms import PulseWave, SourceSignals, resolve


def wave(waveform, dc=0.0, *, tstep=1e-4, tstop=1e-3):
    return resolve(VoltageSource("V1", "1", "0", dc=dc, waveform=waveform), tstep=tstep, tstop=tstop)


def test_a_source_without_waveform_holds_its_dc_value():
    w = resolve(CurrentSource("I1", "1", "0", dc=2.5), tstep=1, tstop=10)
    np.testing.assert_array_equal(w.values(np.array([0.0, 3.0])), [2.5, 2.5])


def test_pulse_omitted_or_zero_times_take_tstep_and_tstop():
    # vsrcload.c: tr, tf default (and 0) -> tstep; pw, per -> tstop
    assert wave(Pulse(0, 1)) == wave(Pulse(0, 1, 0, 0, 0, 0, 0))
    w = wave(Pulse(0, 1))
    assert (w.td, w.tr, w.tf, w.pw, w.per) == (0.0, 1e-4, 1e-4, 1e-3, 1e-3)


def test_pulse_ramps_holds_falls_and_repeats():
    w = wave(Pulse(0, 2, 1e-4, 1e-4, 2e-4, 3e-4, 1e-3), tstop=5e-3)
    t = np.array([0, 1e-4, 1.5e-4, 2e-4, 5e-4, 6e-4, 7e-4, 8e-4, 1.15e-3, 1.25e-3])
    # before td: v1; half-way up: 1; top from td+tr to td+tr+pw; half-way down at +1e-4 into tf; v1 after
    np.testing.assert_allclose(w.values(t), [0, 0, 1, 2, 2, 1, 0, 0, 1, 2], atol=1e-12)


def test_pulse_count_limits_the_number_of_pulses():
    w = wave(Pulse(0, 1, 0, 1e-5, 1e-5, 1e-4, 2e-4, 2), tstop=1e-3)
    np.testing.assert_allclose(w.values(np.array([5e-5, 2.5e-4, 4.5e-4])), [1, 1, 0])


def test_pulse_corners_are_each_edge_of_each_period():
    w = PulseWave(0, 1, td=1, tr=1, tf=1, pw=2, per=10, count=math.inf)
    np.testing.assert_array_equal(w.corners(15), [1, 2, 4, 5, 11, 12, 14, 15])


def test_sine_defaults_to_one_period_over_tstop_and_holds_before_td():
    w = wave(Sine(1, 2), tstop=1e-3)
    assert w.freq == 1e3
    np.testing.assert_allclose(w.values(np.array([0, 2.5e-4])), [1, 3])
    delayed = wave(Sine(0, 1, 1e3, 1e-4, 0, 90))
    # before td the value is vo + va sin(phase)
    np.testing.assert_allclose(delayed.values(np.array([0.0, 1e-4, 3.5e-4])), [1, 1, 0], atol=1e-12)


def test_sine_slope_is_the_derivative_inside_its_piece():
    w = wave(Sine(0, 1, 1e3, 1e-4, 100, 30))
    t = np.array([3e-4, 7e-4])
    h = 1e-9
    np.testing.assert_allclose(w.slopes(t, t), (w.values(t + h) - w.values(t - h)) / (2 * h), rtol=1e-6)
    assert w.slopes(np.array([1e-4]), np.array([5e-5]))[0] == 0.0  # left of td: the flat piece


def test_exp_defaults_follow_ngspice():
    w = wave(Exponential(0, 1), tstep=1e-4)
    assert (w.td1, w.tau1, w.td2, w.tau2) == (1e-4, 1e-4, 2e-4, 1e-4)
    t = np.array([1e-4, 2e-4, 3e-4])
    # after td2 the fall (tau2) adds to the rise (tau1): (1 - e^-2) - (1 - e^-1)
    np.testing.assert_allclose(w.values(t), [0, 1 - math.exp(-1), math.exp(-1) - math.exp(-2)], atol=1e-15)


def test_pwl_interpolates_holds_its_ends_and_repeats_from_r():
    w = wave(PiecewiseLinear((1e-4, 2e-4, 4e-4), (0, 1, -1), repeat=2e-4, delay=1e-4), tstop=2e-3)
    t = np.array([0, 2e-4, 2.5e-4, 4e-4, 5e-4, 6e-4, 7e-4])
    # shifted by td=1e-4: corners at 2e-4 (0), 3e-4 (1), 5e-4 (-1); after 5e-4 it repeats 3e-4 -> 5e-4
    np.testing.assert_allclose(w.values(t), [0, 0, 0.5, 0, -1, 0, -1], atol=1e-12)


def test_pwl_with_a_vertical_step_reads_the_left_value_on_the_step():
    w = wave(PiecewiseLinear((0, 1e-4, 1e-4, 2e-4), (0, 0, 1, 1)))
    np.testing.assert_allclose(w.values(np.array([1e-4, 1.5e-4])), [0, 1])


def test_pwl_repeat_must_be_one_of_its_times():
    with pytest.raises(CircuitError):
        wave(PiecewiseLinear((0, 1e-4), (0, 1), repeat=5e-5))


def test_hermite_data_of_a_linear_piece_is_exact_even_next_to_a_jump():
    signals = SourceSignals([wave(PiecewiseLinear((0, 1e-4, 1e-4, 3e-4), (0, 2, 5, 1)))])
    p0, p1, m0, m1 = signals.hermite(np.array([0.0, 1e-4]), np.array([1e-4, 3e-4]))
    np.testing.assert_allclose(p0[0], [0, 5])
    np.testing.assert_allclose(p1[0], [2, 1])
    np.testing.assert_allclose(m0[0], [2, -4])
    np.testing.assert_allclose(m1[0], m0[0])


def test_corners_merge_every_source_inside_the_run():
    signals = SourceSignals([wave(Pulse(0, 1, 1e-4, 1e-4, 1e-4, 1e-4, 1e-3)), wave(Exponential(0, 1, 3e-4, 1e-4))])
    np.testing.assert_allclose(signals.corners(1e-3), [1e-4, 2e-4, 3e-4, 4e-4])


def test_smooth_sources_ask_for_more_pieces_when_the_tolerance_tightens():
    signals = SourceSignals([wave(Sine(0, 1, 1e3))])
    a, b = np.array([0.0]), np.array([1e-3])
    assert signals.substeps(a, b, rtol=1e-9)[0] > signals.substeps(a, b, rtol=1e-5)[0] > 1


@pytest.mark.parametrize(
    "waveform",
    [
        Pulse(0, 2, 1e-4, 1e-4, 2e-4, 3e-4, 1e-3),
        Pulse(0, 1, 0, 1e-5, 1e-5, 1e-4, 2e-4, 2),
        Pulse(1, -1, 0, 0, 0, 5e-4, 4e-4),  # the period cuts the pulse short
        Sine(0.5, 2, 3e3, 1e-4, 200, 30),
        Exponential(0, 1, 1e-4, 1e-4, 4e-4, 2e-4),
        PiecewiseLinear((0, 1e-4, 1e-4, 3e-4), (0, 1, 2, -1), repeat=1e-4),
        None,
    ],
)
def test_the_value_at_one_time_is_the_vectorised_value(waveform):
    # the transient's time loop asks for one time at a time (`at`); it must be `values`, corners included
    w = wave(waveform, dc=0.75, tstop=5e-3)
    t = np.concatenate([np.linspace(-1e-4, 5e-3, 2001), w.corners(5e-3)])
    scalar = np.array([w.at(float(time)) for time in t])
    np.testing.assert_allclose(scalar, w.values(t), rtol=1e-15, atol=1e-15)
    signals = SourceSignals([w, wave(Sine(0, 1, 1e3))])
    np.testing.assert_array_equal(signals.at(2.5e-4), signals.values(np.array([2.5e-4]))[:, 0])
    assert signals.at(2.5e-4)[1] == pytest.approx(math.sin(2 * math.pi * 0.25))


def test_a_late_corner_of_a_pulse_train_is_no_jump_but_a_period_cutting_a_pulse_short_is_one():
    # a 2 ns edge at 49 us: the limits read off the wrapped time differ by 2e-12 of the amplitude (rounding)
    train = SourceSignals([wave(Pulse(0, 1, 0, 2e-9, 2e-9, 3e-6, 7e-6), tstep=6e-8, tstop=6.4e-5)])
    times = np.unique(np.concatenate([[0.0], train.corners(6.4e-5), [6.4e-5]]))
    starts, ends, jumps = train.stretches(times)
    assert not jumps.any()
    np.testing.assert_allclose(starts[0, 1:], ends[0, :-1], atol=1e-10)
    cut = SourceSignals([wave(Pulse(0, 1, 0, 2e-9, 2e-9, 3e-6, 3.002e-6), tstep=6e-8, tstop=6.4e-5)])
    times = np.unique(np.concatenate([[0.0], cut.corners(6.4e-5), [6.4e-5]]))
    _, _, jumps = cut.stretches(times)
    np.testing.assert_allclose(times[1:-1][jumps[1:]], 3.002e-6 * np.arange(1, 22), rtol=1e-12)
