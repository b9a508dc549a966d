"""Differential tests: netc's op, ac and tran against ngspice 39 on random and hand-picked circuits."""

from __future__ import annotations

import numpy as np
import pytest

import netc
from tests.support import ngspice
from tests.support.circuits import generate

pytestmark = [
    pytest.mark.ngspice,
    pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed"),
]

KINDS = ("R", "C", "L", "K", "E", "F", "G", "H", "V")
AC_SEEDS = range(30)
TRAN_SEEDS = range(20)


def random_circuit(seed: int, *, pulse: bool = False):
    return generate(1000 + seed, n_nodes=2 + seed % 5, kinds=KINDS, pulse=pulse)


@pytest.mark.parametrize("seed", AC_SEEDS)
def test_ac_of_random_circuits_agrees_with_ngspice_to_1e_5(seed):
    circuit = random_circuit(seed)
    signals = circuit.signals
    scale = 1.0 / (2 * np.pi * circuit.time_scale)
    freqs, reference = ngspice.run_ac(circuit.text, signals, ("dec", 20, scale * 1e-3, scale * 1e3))
    _, ours = netc.ac(netc.parse(circuit.text), freqs, outputs=signals)
    # a signal that is zero by the circuit's structure comes out of both as rounding noise: compare it
    # against the largest signal of its kind (voltages, currents), not against itself
    kind = {s: s[0] for s in signals}
    largest = {k: max(np.abs(reference[s]).max() for s in signals if kind[s] == k) for k in set(kind.values())}
    for signal in signals:
        expected = reference[signal]
        floor = 1e-6 * np.abs(expected).max() + 1e-9 * largest[kind[signal]]
        error = np.abs(ours[signal] - expected) / (np.abs(expected) + floor)
        assert error.max() <= 1e-5, f"{signal}: relative error {error.max():.2e}\n{circuit.text}"


@pytest.mark.parametrize("seed", TRAN_SEEDS)
def test_pulse_transient_of_random_circuits_agrees_with_a_tight_ngspice_run(seed):
    # The reference is ngspice with reltol 1e-6 and internal steps of at most tstep/1000; its own error is
    # estimated by the change from tstep/100 (a stiff random circuit can still be moving there) and added
    # to the 2e-3 of full scale that netc must meet.
    circuit = random_circuit(seed, pulse=True)
    signals = circuit.signals
    T = circuit.time_scale
    tstep, tstop = T / 50, 4 * T
    time, reference = ngspice.run_tran(circuit.text, signals, tstep, tstop, tmax=tstep / 1000)
    _, coarse = ngspice.run_tran(circuit.text, signals, tstep, tstop, tmax=tstep / 100)
    ours_time, ours = netc.transient(netc.parse(circuit.text), tstep=tstep, tstop=tstop, outputs=signals)
    common = min(time.size, ours_time.size)
    np.testing.assert_allclose(ours_time[:common], time[:common], rtol=1e-12, atol=1e-15 * tstop)
    for signal in signals:
        expected = reference[signal][:common]
        full_scale = np.abs(expected).max()
        settled = np.abs(coarse[signal][:common] - expected).max()
        error = np.abs(ours[signal][:common] - expected).max()
        assert error <= 2e-3 * full_scale + settled + 1e-15, (
            f"{signal}: {error / max(full_scale, 1e-300):.2e} of full scale (ngspice's own change {settled:.2e})"
        )


OP_CASES = {
    "source currents and a current source's direction": """signs
V1 1 0 5
R1 1 2 1k
I1 0 2 2m
R2 2 0 2k
""",
    "inductor short and capacitor open": """lc
V1 1 0 DC 3
L1 1 2 1m
R1 2 0 100
C1 2 3 1u
R2 3 0 1k
""",
    "controlled sources E F G H": """controlled
V1 1 0 1
R1 1 0 1k
E1 2 0 1 0 3
R2 2 0 1k
VS 3 4 0
G1 0 3 1 0 1m
R3 4 0 500
F1 0 5 VS 2
R4 5 0 1k
H1 6 0 VS 100
R5 6 0 1k
""",
    "a source given only a PULSE uses its value at t = 0": """pulse
V1 1 0 PULSE(2 5 1m)
R1 1 2 1k
R2 2 0 3k
""",
}


@pytest.mark.parametrize("name", OP_CASES)
def test_op_agrees_with_ngspice_in_sign_and_value(name):
    text = OP_CASES[name]
    circuit = netc.parse(text)
    ours = netc.operating_point(circuit)
    reference = ngspice.run_op(text, list(ours))
    for signal, value in ours.items():
        assert value == pytest.approx(reference[signal], rel=1e-9, abs=1e-12), signal


IC_CASES = {
    "ic line held during the operating point": ("rc\nV1 1 0 1\nR1 1 2 1k\nC1 2 0 1u\n.ic v(2)=0.25\n", False),
    "capacitor IC= ignored without uic": ("rc\nV1 1 0 1\nR1 1 2 1k\nC1 2 0 1u IC=0.5\n", False),
    "capacitor IC= with uic": ("rc\nV1 1 0 1\nR1 1 2 1k\nC1 2 0 1u IC=0.5\n", True),
    "series RLC ringing from an initial capacitor voltage": (
        "rlc\nR1 1 2 20\nL1 2 3 10m\nC1 3 0 1u IC=5\nR2 1 0 1m\n",
        True,
    ),
    "source waveform at t = 0 for the operating point": (
        "p\nV1 1 0 DC 5 PULSE(1 2 1m 1u 1u 1 2)\nR1 1 2 1k\nC1 2 0 1u\n",
        False,
    ),
}


@pytest.mark.parametrize("name", IC_CASES)
def test_initial_conditions_follow_ngspice(name):
    text, uic = IC_CASES[name]
    circuit = netc.parse(text)
    signals = [f"v({n})" for n in circuit.nodes]
    tstep, tstop = 2e-5, 3e-3
    time, reference = ngspice.run_tran(text, signals, tstep, tstop, uic=uic, tmax=tstep / 100)
    _, ours = netc.transient(circuit, tstep=tstep, tstop=tstop, uic=uic, outputs=signals)
    for signal in signals:
        expected = reference[signal]
        error = np.abs(ours[signal][: expected.size] - expected).max()
        assert error <= 2e-3 * max(np.abs(expected).max(), 1e-3), f"{signal}: {error:.2e}"


MEMORYLESS = {
    "the issue's divider": ("memoryless\nV1 1 0 1\nR1 1 0 10k\n", ["v(1)", "i(V1)", "i(R1)"], 1e-9, 6e-9),
    "pulse and sine sources": (
        "memoryless, two sources\nV1 1 0 PULSE(0 2 1n 1n 1n 2n 10n)\nR1 1 2 10k\nR2 2 0 30k\n"
        "I1 0 2 SIN(0 1u 100meg)\nE1 3 0 2 0 -2\nR3 3 0 1k\n",
        ["v(2)", "v(3)", "i(R1)", "i(E1)"],
        1e-10,
        2e-8,
    ),
}


@pytest.mark.parametrize("name", MEMORYLESS)
def test_transient_of_a_circuit_without_states_is_its_algebraic_response_as_ngspice_gives_it(name):
    # issue 16 item 3: no capacitor or inductor, so no state: this ended in "cannot reshape array of size 0"
    text, signals, tstep, tstop = MEMORYLESS[name]
    time, reference = ngspice.run_tran(text, signals, tstep, tstop)
    ours_time, ours = netc.transient(netc.parse(text), tstep=tstep, tstop=tstop, outputs=signals)
    np.testing.assert_allclose(ours_time, time, rtol=1e-12, atol=1e-15 * tstop)
    for signal in signals:
        # ngspice's points are interpolated linearly onto the grid: exact for the pulse, 1e-6 for the sine
        full_scale = np.abs(reference[signal]).max()
        np.testing.assert_allclose(ours[signal], reference[signal], rtol=0, atol=1e-5 * full_scale, err_msg=signal)
