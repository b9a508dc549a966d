"""The sparse transient (Radau IIA read through its collocation polynomials) on every benchmark shape and waveform.

Each case is a small instance of a ``bench/shapes.py`` or ``bench/ladders.py``
circuit, integrated through its descriptor (the path large circuits take)
and compared with a tight ngspice run; the closed forms check the reading
between steps on their own.
"""

from __future__ import annotations

import numpy as np
import pytest

import netc
from bench.ladders import sallen_key_cascade
from bench.shapes import busy_line, line_delay, random_network, rc_mesh
from netc.compiler import build_descriptor
from netc.solvers import implicit
from netc.solvers.collocation import lagrange_weights
from netc.solvers.timegrid import corner_stops
from netc.solvers.transient import transient
from tests.support import ngspice

#: (name, netlist text, output, tstep, tstop): the shapes of bench/bench_shapes.py, smaller
SHAPES = [
    ("line PULSE", busy_line(30, source="DC 0 PULSE(0 1 0 20n 20n 1 2)"), "v(n30)", line_delay(30) / 100,
     10 * line_delay(30)),
    ("line SIN", busy_line(30, source="DC 0 SIN(0 1 2meg)"), "v(n30)", line_delay(30) / 100, 10 * line_delay(30)),
    ("mesh PWL", rc_mesh(10, source="DC 0 PWL(0 0 1n 1 200n 1 250n -0.5)"), "v(x9_9)", 5e-10, 5e-7),
    ("mesh step", rc_mesh(10, source="DC 0 PULSE(0 1 0 0 0 1 2)"), "v(x9_9)", 5e-10, 5e-7),
    ("Sallen-Key PULSE", sallen_key_cascade(6, pulse="PULSE(0 1 0 10u 10u 2m 4m)"), "v(o5)", 1e-5, 1e-2),
    ("Sallen-Key SIN", sallen_key_cascade(6, pulse="SIN(0 1 500)"), "v(o5)", 1e-5, 1e-2),
    ("network SIN", random_network(40, source="DC 0 SIN(0 1 100meg)"), "v(k39)", 1e-10, 5e-8),
]  # fmt: skip


def _stepped(text: str, output: str, tstep: float, tstop: float) -> np.ndarray:
    return transient(build_descriptor(netc.parse(text), outputs=[output]), tstep=tstep, tstop=tstop)[1][output]


@pytest.mark.ngspice
@pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")
@pytest.mark.parametrize("name, text, output, tstep, tstop", SHAPES, ids=[case[0] for case in SHAPES])
def test_every_shape_and_waveform_is_within_2e_3_of_full_scale_of_a_tight_ngspice_run(name, text, output, tstep, tstop):
    _, reference = ngspice.run_tran(text, [output], tstep, tstop)
    expected = reference[output]
    ours = _stepped(text, output, tstep, tstop)[: expected.size]
    assert np.abs(ours - expected).max() <= 2e-3 * np.abs(expected).max()


@pytest.mark.ngspice
@pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")
def test_a_cascade_past_a_pulse_corner_is_not_passed_in_one_long_step():
    # regression: a long step past a slope corner left the cascade's modes unresolved and the filtered error
    # estimate passed it (9e-4 of full scale at any rtol); the wanted step now shrinks at every corner
    text, output, tstep, tstop = sallen_key_cascade(20), "v(o19)", 1e-4, 0.1
    _, reference = ngspice.run_tran(text, [output], tstep, tstop)
    expected = reference[output]
    ours = _stepped(text, output, tstep, tstop)[: expected.size]
    assert np.abs(ours - expected).max() <= 1e-4 * np.abs(expected).max()


def test_a_smooth_response_takes_fewer_steps_than_output_points_and_is_read_between_them(monkeypatch):
    # RC low-pass from a 5 us ramp to 1 V, RC = 1 ms, 2000 output points: past the ramp the closed form is
    # v(2) = 1 - (RC / tr) exp(-t / RC) (exp(tr / RC) - 1), and on it v(2) = (t - RC (1 - exp(-t / RC))) / tr
    steps = _counted_steps(monkeypatch)
    text = "rc\nV1 1 0 PULSE(0 1 0 5u 5u 1 2)\nR1 1 2 1k\nC1 2 0 1u\n"
    time, response = transient(build_descriptor(netc.parse(text), outputs=["v(2)"]), tstep=5e-6, tstop=1e-2)
    tau, rise = 1e-3, 5e-6
    ramp = (time - tau * (1 - np.exp(-time / tau))) / rise
    after = 1 - (tau / rise) * np.exp(-time / tau) * (np.exp(rise / tau) - 1)
    np.testing.assert_allclose(response["v(2)"], np.where(time <= rise, ramp, after), rtol=0, atol=2e-5)
    assert len(steps) < time.size / 4


def test_the_collocation_basis_reproduces_a_cubic_through_the_radau_nodes():
    # u(theta) = theta^3 - 2 theta^2 + 3 theta has u(0) = 0: its increments at the nodes give it back, and its slope
    theta = np.linspace(0.0, 1.0, 11)
    values, slopes = lagrange_weights(implicit._NODES, theta)

    def u(t):
        return t**3 - 2 * t**2 + 3 * t

    np.testing.assert_allclose(u(implicit._NODES) @ values, u(theta), atol=1e-13)
    np.testing.assert_allclose(u(implicit._NODES) @ slopes, 3 * theta**2 - 4 * theta + 3, atol=1e-12)


def test_a_response_of_degree_two_is_read_exactly_between_the_steps():
    # C v' = v(2) = 3 t (a VCCS from a PWL ramp into a 1 F capacitor): v = 1.5 t^2, which the collocation
    # polynomial of degree 3 holds exactly
    text = "cube\nG1 0 1 2 0 1\nV2 2 0 PWL(0 0 1 3)\nC1 1 0 1\nR1 1 0 1e30\n"
    time, response = transient(build_descriptor(netc.parse(text), outputs=["v(1)"]), tstep=0.01, tstop=1.0)
    np.testing.assert_allclose(response["v(1)"], 1.5 * time**2, rtol=1e-9, atol=1e-12)


def test_the_steps_stop_at_corners_moved_onto_nearby_output_times_and_at_the_end():
    grid = np.linspace(0.0, 1.0, 11)
    stops = corner_stops(grid, np.array([0.3 + 1e-12, 0.45, 1.0, 2.0]))
    np.testing.assert_array_equal(stops, [0.0, grid[3], 0.45, 1.0])


def _counted_steps(monkeypatch) -> list:
    steps = []
    step = implicit._Rules.step

    def counted(self, *args):
        steps.append(1)
        return step(self, *args)

    monkeypatch.setattr(implicit._Rules, "step", counted)
    return steps


#: lossy lines whose ringing near the cutoff (10 MHz) is attenuated by e^-6.3 (2 Ohm a section against 63 Ohm,
#: 200 sections) before the far end, where the output is: the 20 000-section line's regime, small
LOSSY = [
    ("PULSE", "DC 0 PULSE(0 1 0 2n 2n 3u 7u)"),
    ("SIN", "DC 0 SIN(0 1 300k)"),
    ("PWL", "DC 0 PWL(0 0 1n 1 4u 1 4.01u -0.5)"),
]


@pytest.mark.ngspice
@pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")
@pytest.mark.parametrize("source", [s for _, s in LOSSY], ids=[name for name, _ in LOSSY])
def test_a_busy_lossy_line_stepped_for_its_output_stays_within_2e_3_of_full_scale(monkeypatch, source):
    text, output, stop = busy_line(200, r=2.0, source=source), "v(n200)", 10 * line_delay(200)
    _, reference = ngspice.run_tran(text, [output], stop / 1000, stop)
    expected = reference[output]
    steps = _counted_steps(monkeypatch)
    ours = _stepped(text, output, stop / 1000, stop)[: expected.size]
    assert np.abs(ours - expected).max() <= 2e-3 * np.abs(expected).max()
    observed = len(steps)
    monkeypatch.setattr(implicit, "_observed", lambda *args: None)  # every unknown held to its own tolerance
    steps.clear()
    _stepped(text, output, stop / 1000, stop)
    assert observed <= len(steps)  # a step passes when either test does


#: a tank (Q = 100 at 50 MHz) rings at node a after a 1 ns edge; the output is a 1.6 MHz RC low-pass off it
RINGING = """tank behind a low-pass
V1 in 0 PULSE(0 1 0 1n 1n 1 2)
R1 in a 50
Lt a t 100n
Rt t 0 0.314
Ct a 0 101.3p
R2 a out 1k
C2 out 0 100p
"""


@pytest.mark.ngspice
@pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")
def test_an_unobserved_ringing_mode_leaves_the_output_within_2e_3_and_is_resolved_once_it_is_one(monkeypatch):
    tstep, tstop = 2e-9, 2e-6
    _, reference = ngspice.run_tran(RINGING, ["v(out)", "v(a)"], tstep, tstop)
    steps = _counted_steps(monkeypatch)
    ours = _stepped(RINGING, "v(out)", tstep, tstop)[: reference["v(out)"].size]
    assert np.abs(ours - reference["v(out)"]).max() <= 2e-3 * np.abs(reference["v(out)"]).max()
    unobserved = len(steps)
    steps.clear()
    both = transient(build_descriptor(netc.parse(RINGING), outputs=["v(out)", "v(a)"]), tstep=tstep, tstop=tstop)[1]
    for signal in ("v(out)", "v(a)"):
        expected = reference[signal]
        assert np.abs(both[signal][: expected.size] - expected).max() <= 2e-3 * np.abs(expected).max()
    assert unobserved <= len(steps)  # another output can only hold the steps to more


#: lossy lines (5 Ohm a section against 31.6 Ohm, 200 sections) whose far end reaches 4e-5 (SIN) and 2e-5 (a 20 ns
#: pulse) of the source: outputs far below the circuit's largest voltage, held to their own full scale
ATTENUATED = [("SIN", "DC 0 SIN(0 1 3meg)"), ("PULSE", "DC 0 PULSE(0 1 0 5n 5n 20n 1)")]


@pytest.mark.ngspice
@pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")
@pytest.mark.parametrize("source", [s for _, s in ATTENUATED], ids=[name for name, _ in ATTENUATED])
def test_a_far_end_at_1e_5_of_the_source_is_within_2e_3_of_its_own_full_scale(source):
    text, outputs, stop = busy_line(200, r=5.0, source=source), ["v(n0)", "v(n100)", "v(n200)"], 10 * line_delay(200)
    _, reference = ngspice.run_tran(text, outputs, stop / 1000, stop)
    ours = transient(build_descriptor(netc.parse(text), outputs=outputs), tstep=stop / 1000, tstop=stop)[1]
    assert np.abs(reference["v(n200)"]).max() < 1e-4  # V, of the 1 V source
    for signal in outputs:
        expected = reference[signal]
        assert np.abs(ours[signal][: expected.size] - expected).max() <= 2e-3 * np.abs(expected).max()
