"""SIN inputs' sinusoidal steady states split off the sparse transient (``netc.solvers.steady``).

The references are independent of the split: the exact hold of the dense
state-space model (``netc.solvers.hold``), a closed form, and a tight
ngspice run.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.sparse as sp

import netc
from bench.shapes import busy_line, line_delay
from netc.compiler import build_descriptor
from netc.solvers import implicit
from netc.solvers.ordering import permuted
from netc.solvers.steady import SteadySines
from netc.solvers.transient import transient
from netc.solvers.waveforms import SourceSignals
from tests.support import ngspice

#: SIN with every parameter in play: offset, delay, damping, phase
WAVES = [
    "SIN(0 1 3meg)",
    "SIN(0.5 1 3meg)",
    "SIN(0 1 3meg 1u)",
    "SIN(0 1 3meg 0 2e5)",
    "SIN(0 1 3meg 0 0 30)",
    "SIN(0.5 1 3meg 1u 2e5 30)",
    "SIN(0 1 3meg 1.0013u 0 -60)",
]


def _steps(monkeypatch) -> list[float]:
    """The length of every Radau IIA step the transient tries, appended as it runs."""
    lengths = []
    step = implicit._Rules.step

    def counted(self, p, h, inputs):
        lengths.append(h)
        return step(self, p, h, inputs)

    monkeypatch.setattr(implicit._Rules, "step", counted)
    return lengths


@pytest.mark.parametrize("wave", WAVES)
def test_a_line_under_every_kind_of_sin_matches_the_exact_hold_of_its_state_space_model(wave):
    text, output = busy_line(20, source=f"DC 0.2 {wave}"), "v(n20)"
    tstep, tstop = 5e-9, 5e-6
    circuit = netc.parse(text)
    _, exact = transient(netc.compile(circuit, outputs=[output]), tstep=tstep, tstop=tstop)
    _, ours = transient(build_descriptor(circuit, outputs=[output]), tstep=tstep, tstop=tstop)
    assert np.abs(ours[output] - exact[output]).max() <= 2e-4 * np.abs(exact[output]).max()


def test_a_long_sin_run_takes_the_longest_steps_once_the_start_has_died_out(monkeypatch):
    # regression: every period of the sinusoid was resolved to the end of the run (over 20 steps a period);
    # closed form of tau y' + y = sin(w t), y(0) = 0: (sin w t - w tau cos w t + w tau e^(-t / tau)) / (1 + (w tau)^2)
    tau, freq, periods = 1e-3, 1e4, 500
    text = f"rc\nV1 1 0 SIN(0 1 {freq:g})\nR1 1 2 1k\nC1 2 0 {tau / 1e3:g}\n"
    tstop = periods / freq
    lengths = _steps(monkeypatch)
    time, ours = transient(build_descriptor(netc.parse(text), outputs=["v(2)"]), tstep=tstop / 1000, tstop=tstop)
    wt = 2 * math.pi * freq * tau
    closed = np.sin(2 * math.pi * freq * time) - wt * np.cos(2 * math.pi * freq * time) + wt * np.exp(-time / tau)
    closed /= 1 + wt**2
    assert np.abs(ours["v(2)"] - closed).max() <= 2e-3 * np.abs(closed).max()
    assert len(lengths) < 200 and max(lengths) == pytest.approx(tstop / 50)


def test_the_far_end_of_a_line_stays_at_rest_until_the_wave_arrives():
    """The split waits until the response has reached every unknown: before, z = -x_p would have to cancel."""
    sections = 100
    text, output = busy_line(sections, source="DC 0 SIN(0 1 2meg)"), f"v(n{sections})"
    tstop = 10 * line_delay(sections)
    circuit = netc.parse(text)
    time, exact = transient(netc.compile(circuit, outputs=[output]), tstep=tstop / 1000, tstop=tstop)
    _, ours = transient(build_descriptor(circuit, outputs=[output]), tstep=tstop / 1000, tstop=tstop)
    scale = np.abs(exact[output]).max()
    ahead = time < 0.5 * line_delay(sections)  # the exact response there is below 1e-30 of its scale
    assert np.abs(exact[output][ahead]).max() <= 1e-30 * scale and np.abs(ours[output][ahead]).max() <= 1e-9 * scale
    assert np.abs(ours[output] - exact[output]).max() <= 2e-3 * scale


def _pencil(text: str, output: str):
    desc = build_descriptor(netc.parse(text), outputs=[output])
    order = np.arange(desc.size)
    return permuted(order, desc.E, desc.A), sp.csr_array(desc.B), (desc.C, desc.F, desc.D), desc


def test_a_sinusoid_at_an_undamped_resonance_is_not_split():
    # series L C, no loss: (s E - A) at s = j / sqrt(L C) is singular
    inductance, capacitance = 1e-3, 1e-6
    freq = 1 / (2 * math.pi * math.sqrt(inductance * capacitance))
    text = f"lc\nV1 1 0 SIN(0 1 {freq!r})\nL1 1 2 {inductance:g}\nC1 2 0 {capacitance:g}\nR1 2 0 1e12\n"
    pencil, B, outputs, desc = _pencil(text, "v(2)")
    signals = SourceSignals.from_sources(desc.sources, tstep=1e-5, tstop=1e-2)
    assert SteadySines.split(pencil, B, outputs, signals, scale=1.0) is None


def test_the_steady_state_solves_the_circuit_under_its_sinusoid():
    """x_p = Im(X e^(s t)) with (s E - A) X = b a: the residual of E x_p' - A x_p - b u_sin at a few times."""
    text = busy_line(10, source="DC 0 SIN(0.3 2 5meg 0 1e5 45)")
    pencil, B, outputs, desc = _pencil(text, "v(n10)")
    signals = SourceSignals.from_sources(desc.sources, tstep=1e-8, tstop=1e-6)
    steady = SteadySines.split(pencil, B, outputs, signals, scale=1.0)
    on = np.ones(1, dtype=bool)
    s, X = steady.rates[0], steady.states[0]
    wave = signals.waves[0]
    for t in (1e-8, 3.3e-7, 9e-7):
        x = steady.state(on, t, pencil.size)
        xdot = (s * X * np.exp(s * t)).imag
        u = wave.va * math.exp(-wave.theta * t) * math.sin(2 * math.pi * wave.freq * t + wave.phase)
        assert steady.inputs(on, t, 1)[0] == pytest.approx(u, rel=1e-12)
        residual = pencil.E @ xdot - pencil.A @ x - B[:, 0] * u
        assert np.abs(residual).max() <= 1e-9 * np.abs(pencil.A @ x).max()


@pytest.mark.ngspice
@pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")
def test_a_line_under_a_delayed_damped_sin_is_within_2e_3_of_full_scale_of_a_tight_ngspice_run():
    sections = 60
    text, output = busy_line(sections, source="DC 0 SIN(0.1 1 2meg 0.3u 1e5 30)"), f"v(n{sections})"
    tstop = 10 * line_delay(sections)
    _, reference = ngspice.run_tran(text, [output], tstop / 500, tstop)
    expected = reference[output]
    _, ours = transient(build_descriptor(netc.parse(text), outputs=[output]), tstep=tstop / 500, tstop=tstop)
    assert np.abs(ours[output][: expected.size] - expected).max() <= 2e-3 * np.abs(expected).max()
