"""A resistor's ``ac=`` resistance in the compiled models and the time responses, as ngspice 39 uses it.

ngspice's AC (and noise) analysis uses ac=, its operating point and transient R. netc's compiled
models (state space, transfer functions, impedances) are small-signal models, so they use ac= and
agree with ``netc ac``; every time response (the transient, the step and impulse responses, the
free and forced parts), through a model or not, uses R. The circuit: V1 drives R1 = 2k (ac=6k) into
node 2, which holds R2 = 3k and C1 = 10n to ground, so with R1 at r the gain is R2 / (r + R2) and the
time constant C1 (r || R2) (closed forms beside each assertion).
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import netc
from tests.support import ngspice

DECK = """ac resistance
V1 1 0 DC 2 AC 1 PULSE(0 2 0 1n 1n 1 2)
R1 1 2 2k ac=6k
R2 2 0 3k
C1 2 0 10n
.tran 1u 100u
.end
"""
R1, R1_AC, R2, C1 = 2e3, 6e3, 3e3, 10e-9


def gain(r: float) -> float:
    return R2 / (r + R2)


def tau(r: float) -> float:
    return C1 * r * R2 / (r + R2)


@pytest.fixture
def ckt():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", netc.NetcWarning)
        return netc.parse(DECK, filename="deck.cir")


def quietly(function, *args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", netc.NetcWarning)
        return function(*args, **kwargs)


def test_the_card_says_which_analyses_use_which_resistance(ckt):
    [found] = ckt.warnings
    assert (found.span.file, found.span.line, found.span.column) == ("deck.cir", 3, 1)
    assert found.message == (
        "R1: the AC resistance ac= (6000 ohm) is used by the AC and noise analyses and by the small-signal "
        "models (compile, tf, impedance); the operating point, DC sweeps and the transient use 2000 ohm, as in ngspice"
    )


def test_the_model_is_small_signal_and_says_so(ckt):
    model = quietly(netc.compile, ckt, outputs=["v(2)"])
    assert np.asarray(model.A) == pytest.approx(np.array([[-1 / tau(R1_AC)]]), rel=1e-12)
    dc_gain = float(np.asarray(model.D - model.C @ np.linalg.solve(model.A, model.B))[0, 0])
    assert dc_gain == pytest.approx(gain(R1_AC), rel=1e-12)  # 1/3, where the operating point's gain is 3/5
    assert any("R1 at the AC resistance (ac=)" in note for note in model.notes)


def test_the_transfer_function_and_the_impedance_use_the_ac_resistance(ckt):
    [h] = quietly(netc.transfer_functions, ckt, outputs=["v(2)"])
    assert h.poles == pytest.approx([-1 / tau(R1_AC)], rel=1e-12)
    assert h.dc_gain == pytest.approx(gain(R1_AC), rel=1e-12)
    z = quietly(netc.impedance, ckt, "2")  # V1 shorted: R1_ac || R2 || C1
    assert z.dc_gain == pytest.approx(R1_AC * R2 / (R1_AC + R2), rel=1e-12)
    assert z.poles == pytest.approx([-1 / tau(R1_AC)], rel=1e-12)


def test_the_model_agrees_with_netc_ac(ckt):
    freqs = np.array([10.0, 1e3, 1e4, 1e5])
    model = quietly(netc.compile, ckt, outputs=["v(2)"])
    _, found = quietly(netc.ac, ckt, freqs, outputs=["v(2)"])
    s = 2j * np.pi * freqs
    closed = gain(R1_AC) / (1 + s * tau(R1_AC))
    A, B, C, D = (np.asarray(m) for m in (model.A, model.B, model.C, model.D))
    through_model = np.array([(C @ np.linalg.solve(x * np.eye(1) - A, B) + D)[0, 0] for x in s])
    assert found["v(2)"] == pytest.approx(closed, rel=1e-12)
    assert through_model == pytest.approx(closed, rel=1e-12)


def test_the_transient_uses_r_through_a_circuit_and_through_its_compiled_model(ckt):
    closed = lambda t: 2 * gain(R1) * (1 - np.exp(-t / tau(R1)))  # noqa: E731 (the 1 ns rise is neglected)
    for subject in (ckt, quietly(netc.compile, ckt, outputs=["v(2)"]), quietly(netc.compilation, ckt, ["v(2)"])):
        time, found = quietly(netc.transient, subject, outputs=["v(2)"])
        late = time > 5e-6
        assert found["v(2)"][late] == pytest.approx(closed(time[late]), rel=2e-3)


def test_the_step_and_impulse_responses_and_the_decomposition_use_r(ckt):
    time, step = quietly(netc.step_response, ckt, "V1", tstep=1e-6, tstop=60e-6, outputs=["v(2)"])
    assert step["v(2)"] == pytest.approx(gain(R1) * (1 - np.exp(-time / tau(R1))), rel=1e-9, abs=1e-12)
    time, impulse, _ = quietly(netc.impulse_response, ckt, "V1", tstep=1e-6, tstop=60e-6, outputs=["v(2)"])
    assert impulse["v(2)"] == pytest.approx(gain(R1) / tau(R1) * np.exp(-time / tau(R1)), rel=1e-9)
    time, free, forced = quietly(netc.decompose, ckt, tstep=1e-6, tstop=60e-6, outputs=["v(2)"])
    assert np.allclose(free["v(2)"], 0.0)  # no IC=: the zero-state part is the whole response, 2 V through R1
    late = time > 5e-6
    assert forced["v(2)"][late] == pytest.approx(2 * gain(R1) * (1 - np.exp(-time[late] / tau(R1))), rel=2e-3)


@pytest.mark.ngspice
@pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")
def test_op_ac_the_model_and_the_transient_agree_with_ngspice(ckt):
    signals = ["v(2)", "i(V1)"]
    op = quietly(netc.operating_point, ckt)
    reference = ngspice.run_op(DECK, signals)
    assert {s: op[s] for s in signals} == pytest.approx(reference, rel=1e-9)
    freqs, theirs = ngspice.run_ac(DECK, signals, ("dec", 5, 10.0, 1e6))
    model = quietly(netc.compile, ckt, outputs=signals)
    A, B, C, D = (np.asarray(m) for m in (model.A, model.B, model.C, model.D))
    for k, f in enumerate(freqs):
        response = C @ np.linalg.solve(2j * np.pi * f * np.eye(A.shape[0]) - A, B) + D
        for row, signal in enumerate(model.outputs):
            assert response[row, 0] == pytest.approx(theirs[signal][k], rel=1e-9), (signal, f)
    grid, tran = ngspice.run_tran(DECK, ["v(2)"], 1e-6, 100e-6)
    time, ours = quietly(netc.transient, model, outputs=["v(2)"])
    assert np.interp(grid, time, ours["v(2)"]) == pytest.approx(tran["v(2)"], rel=1e-3, abs=1e-6)
