"""AC sweep point sets, checked against ngspice 39's own (printed by ``print frequency``)."""

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from netc.netlist.diagnostics import CircuitError
from netc.solvers import sweep_frequencies


def test_dec_10_from_1_to_1k_has_31_points_with_both_ends():
    freqs = sweep_frequencies("dec", 10, 1, 1e3)
    assert freqs.size == 31
    assert freqs[0] == 1.0 and freqs[-1] == pytest.approx(1e3, rel=1e-12)


def test_oct_3_from_1_to_10_stops_below_fstop_like_ngspice():
    # ngspice: 1 1.259921 1.587401 2 2.519842 3.174802 4 5.039684 6.349604 8 (10 points)
    freqs = sweep_frequencies("oct", 3, 1, 10)
    expected = [1, 1.259921, 1.587401, 2, 2.519842, 3.174802, 4, 5.039684, 6.349604, 8]
    np.testing.assert_allclose(freqs, expected, rtol=1e-6)


def test_dec_spans_fstart_to_fstop_in_a_whole_number_of_steps_like_ngspice_39():
    # ngspice: dec 7 3 1234 -> 19 points 3 4.191353 5.855814 ... 1234
    freqs = sweep_frequencies("dec", 7, 3, 1234)
    assert freqs.size == 19
    assert freqs[1] == pytest.approx(4.191353, rel=1e-6)
    assert freqs[-1] == pytest.approx(1234, rel=1e-12)
    # ngspice: dec 10 1 5 -> 1 1.307660 1.709976 2.236068 2.924018 3.823622 5
    np.testing.assert_allclose(
        sweep_frequencies("dec", 10, 1, 5), [1, 1.307660, 1.709976, 2.236068, 2.924018, 3.823622, 5], rtol=1e-6
    )


def test_a_dec_sweep_shorter_than_one_step_gives_its_ends():
    np.testing.assert_array_equal(sweep_frequencies("dec", 1, 1, 5), [1, 5])
    np.testing.assert_array_equal(sweep_frequencies("dec", 10, 3, 3), [3])


def test_lin_3_is_evenly_spaced_and_lin_1_is_one_point():
    np.testing.assert_array_equal(sweep_frequencies("lin", 3, 10, 20), [10, 15, 20])
    np.testing.assert_array_equal(sweep_frequencies("LIN", 1, 10, 20), [10])


def test_lin_2_gives_both_ends():
    np.testing.assert_array_equal(sweep_frequencies("lin", 2, 10, 20), [10, 20])


@pytest.mark.parametrize("args", [("dec", 10, 0, 1e3), ("log", 10, 1, 10), ("dec", 0, 1, 10), ("lin", 5, 20, 10)])
def test_impossible_sweeps_are_circuit_errors(args):
    with pytest.raises(CircuitError):
        sweep_frequencies(*args)


@pytest.mark.parametrize(
    "args, words",
    [
        (("dec", 10**9, 1, 1e6), "6e+09 points"),  # 6e9 points: more than MAX_POINTS
        (("oct", 10**8, 1, 1e3), "points, more than"),
        (("lin", 10**8, 1, 2), "1e+08 points"),
        (("dec", 10**17, 1, 1 + 4.5e-16), "rounds to 1"),  # 19 steps of a ratio within rounding of 1
        (("lin", 5, 1e20, 1e20 + 2e4), "below the resolution"),  # one ulp (16384) up, in steps of 4096
    ],
)
def test_sweeps_too_long_or_too_fine_to_step_are_refused(args, words):
    with pytest.raises(CircuitError, match=words.replace("+", r"\+")):
        sweep_frequencies(*args)


def test_a_sweep_of_max_points_is_made():
    from netc.solvers.sweep import MAX_POINTS

    freqs = sweep_frequencies("lin", MAX_POINTS, 1, MAX_POINTS)
    assert freqs.size == MAX_POINTS and freqs[-1] == MAX_POINTS


@given(st.integers(1, 50), st.floats(1e-3, 1e6), st.floats(1.0, 1e4))
def test_oct_sweeps_step_by_the_points_th_root_of_2_up_to_fstop(points, fstart, ratio):
    fstop = fstart * ratio
    freqs = sweep_frequencies("oct", points, fstart, fstop)
    step = 2.0 ** (1.0 / points)
    np.testing.assert_allclose(freqs[1:] / freqs[:-1], step, rtol=1e-12)
    assert freqs[0] == fstart
    assert freqs[-1] <= fstop * (1 + 1e-3 * step) < freqs[-1] * step * (1 + 1e-12)


@given(st.integers(1, 50), st.floats(1e-3, 1e6), st.floats(1.0, 1e4))
def test_dec_sweeps_take_whole_steps_of_at_most_one_points_th_of_a_decade(points, fstart, ratio):
    fstop = fstart * ratio
    freqs = sweep_frequencies("dec", points, fstart, fstop)
    assert freqs[0] == fstart
    np.testing.assert_allclose(freqs[-1], fstop, rtol=1e-9)
    steps = int(np.floor(np.log10(ratio) * points))
    assert freqs.size == max(steps, 1) + 1 or (ratio == 1 and freqs.size == 1)
    if steps > 1:
        np.testing.assert_allclose(freqs[1:] / freqs[:-1], freqs[1] / freqs[0], rtol=1e-12)
        assert freqs[1] / freqs[0] >= 10.0 ** (1.0 / points) * (1 - 1e-12)


def _added(fstart: float, delta: float, steps: int) -> float:
    """fstart plus ``steps`` additions of delta, one at a time, as ngspice's acan.c adds them."""
    f = fstart
    for _ in range(steps):
        f += delta
    return f


@given(st.integers(3, 200), st.floats(0, 1e6), st.floats(1e-3, 1e6))
# random profile: at 2^19 Hz the step of 1e-5 Hz is 9e4 roundings of the frequency, and the 197
# additions drift 1.3e-3 of a step past fstop; ngspice 39 then gives 197 points too, the same last bit
@example(198, 524288.0, 0.001953125)
def test_lin_sweeps_have_the_requested_number_of_points(points, fstart, span):
    """All of them, unless the additions' rounding carries the last past fstop by more than 1e-3 of a step."""
    fstop = fstart + span
    freqs = sweep_frequencies("lin", points, fstart, fstop)
    delta = (fstop - fstart) / (points - 1)
    drifted = _added(fstart, delta, points - 1) > fstop + 1e-3 * delta
    assert freqs.size == points - drifted
    np.testing.assert_allclose(freqs[-1], fstop, rtol=1e-9)
