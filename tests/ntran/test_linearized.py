"""The linearized transient beside the non-linear one (``netc.transient(..., linearized=True)``), against closed forms."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

import netc
from netc.netlist.waveforms import Exponential, PiecewiseLinear, Pulse, Sine
from netc.solvers.ntran.linearized import deviation_circuit
from netc.solvers.waveforms import SourceSignals

SAMPLES = Path(__file__).resolve().parents[2] / "samples" / "nonlinear"

#: ngspice 39's thermal voltage at 27 C (CONSTboltz, CHARGE, REFTEMP)
VT = 1.38064852e-23 * 300.15 / 1.6021766208e-19


def test_lotka_volterra_linearized_at_the_centre_is_the_harmonic_oscillator():
    """The operating point is the centre (1, 1), where ngspice's .op lands too: its Newton starts from the
    ``.ic`` state (0.1, 1). There the Jacobian is [[0, b c/d], [-d a/b, 0]] = [[0, 1], [-1, 0]]: from the
    deviation (-0.9, 0), pred = 1 - 0.9 cos t and prey = 1 + 0.9 sin t."""
    time, y, lin = netc.transient(netc.load(SAMPLES / "lotka_volterra_orbits.cir"), tstop=3.0, linearized=True)
    assert list(lin) == list(y) == ["v(pred)", "v(prey)"]
    assert np.allclose(lin["v(pred)"], 1 - 0.9 * np.cos(time), rtol=1e-7, atol=1e-12)
    assert np.allclose(lin["v(prey)"], 1 + 0.9 * np.sin(time), rtol=1e-7, atol=1e-12)
    assert np.max(np.abs(y["v(pred)"] - lin["v(pred)"])) > 0.5  # the orbit from (0.1, 1) is far from an ellipse


def test_pendulum_linearized_is_the_damped_oscillator():
    """theta'' + (b/l) theta' + (g/l) theta = 0 from (pi/3, 0): e^(-t/2) (cos wd t + sin(wd t) / (2 wd)) pi/3."""
    time, y, lin = netc.transient(netc.load(SAMPLES / "pendulum_friction_swing.cir"), tstop=5.0, linearized=True)
    wd = np.sqrt(9.81 - 0.25)
    expected = np.pi / 3 * np.exp(-time / 2) * (np.cos(wd * time) + np.sin(wd * time) / (2 * wd))
    assert np.max(np.abs(lin["v(theta)"] - expected)) <= 1e-7
    assert np.max(np.abs(y["v(theta)"] - expected)) > 1e-2  # sin(theta) is not theta at 60 degrees


def test_diode_rc_linearized_is_the_first_order_response_to_the_deviation():
    """A 10 mV sine on 5 V DC into R = 1k, D1 || C1: C v' = (u - v)/R - gd v in deviations, gd = (Id + IS)/Vt + gmin.

    From rest (the deviation is 0 at t = 0): v = b/(a^2 + w^2) (a sin wt - w cos wt + w e^(-a t)),
    a = (1/R + gd)/C, b = A/(R C); the operating point added back.
    """
    text = "d\nV1 1 0 DC 5 SIN(5 0.01 1k)\nR1 1 2 1k\nD1 2 0 dm\nC1 2 0 1u\n.model dm D(IS=1e-14)\n.tran 10u 3m\n"
    circuit = netc.parse(text)
    time, y, lin = netc.transient(circuit, outputs=["v(2)", "i(V1)"], linearized=True)
    op = netc.operating_point(circuit)
    current = -op["i(V1)"]
    assert current == pytest.approx((5 - op["v(2)"]) / 1e3, rel=1e-9)
    gd = (current + 1e-14) / VT + 1e-12
    a, b, w = (1e-3 + gd) / 1e-6, 0.01 / (1e3 * 1e-6), 2 * np.pi * 1e3
    deviation = b / (a * a + w * w) * (a * np.sin(w * time) - w * np.cos(w * time) + w * np.exp(-a * time))
    assert np.max(np.abs(lin["v(2)"] - op["v(2)"] - deviation)) <= 1e-5 * np.ptp(deviation)
    source = 0.01 * np.sin(w * time) - deviation  # i(V1) = -(u - v)/R
    assert np.max(np.abs(lin["i(V1)"] - op["i(V1)"] + source / 1e3)) <= 1e-5 * np.ptp(source / 1e3)
    # at 10 mV the circuit itself is its linearization to the square of the amplitude (10 mV / 2 Vt = 0.2)
    assert np.max(np.abs(y["v(2)"] - lin["v(2)"])) <= 0.02 * np.ptp(deviation)


@pytest.mark.parametrize(
    "wave, dc",
    [
        (Pulse(1.0, 3.0, 1e-3, 1e-4, 1e-4, 1e-3, 3e-3), 1.0),
        (Sine(2.0, 1.0, 500.0), 2.0),
        (Exponential(-1.0, 2.0, 1e-3, 1e-3), 0.5),
        (PiecewiseLinear((0.0, 1e-3, 2e-3), (4.0, -1.0, 2.0)), 4.0),
        (None, 3.0),
    ],
)
def test_each_source_becomes_its_deviation_from_its_dc_value(wave, dc):
    circuit = netc.parse("s\nV1 1 0 1\nR1 1 2 1k\nD1 2 0 dm\n.model dm D\n")
    source = circuit.elements[0].__class__("V1", "1", "0", dc=dc, waveform=wave)
    circuit = dataclasses.replace(circuit, elements=(source, *circuit.elements[1:]))
    shifted = next(e for e in deviation_circuit(netc.linearize(circuit)).elements if e.name == "V1")
    times = np.linspace(0, 5e-3, 101)
    given = SourceSignals.from_sources([source], tstep=1e-4, tstop=5e-3).values(times)[0]
    found = SourceSignals.from_sources([shifted], tstep=1e-4, tstop=5e-3).values(times)[0]
    assert shifted.dc == 0.0
    assert np.allclose(found, given - dc, rtol=0, atol=1e-12)


def test_a_linear_circuit_has_no_separate_linearization():
    with pytest.raises(netc.ArgumentError, match="its own linearization"):
        netc.transient(netc.parse("rc\nV1 1 0 1\nR1 1 2 1k\nC1 2 0 1u\n"), tstep=1e-4, tstop=1e-3, linearized=True)
