"""The ngspice harness and the circuit generator, checked against closed forms and a dense MNA."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given

from tests.support import dense_mna, ngspice
from tests.support._deck import Probe, prepare_deck
from tests.support.circuits import DEGENERATE, circuits, generate

needs_ngspice = pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")

RC_LOWPASS = """rc low-pass
V1 in 0 DC 1 AC 1
R1 in out 1k
C1 out 0 1u
.ac dec 10 1 1e6
.end
"""


def _ngspice(test):
    """Mark a test as a differential one and skip it without ngspice."""
    return pytest.mark.ngspice(needs_ngspice(test))


@_ngspice
def test_rc_lowpass_ac_is_one_over_one_plus_j_omega_rc():
    freqs, out = ngspice.run_ac(RC_LOWPASS, ["v(out)", "i(V1)", "i(R1)", "i(C1)"], ("dec", 10, 1.0, 1e6))
    omega_rc = 2 * np.pi * freqs * 1e-3
    assert freqs[0] == pytest.approx(1.0) and freqs[-1] == pytest.approx(1e6) and len(freqs) == 61
    np.testing.assert_allclose(np.abs(out["v(out)"]), 1 / np.sqrt(1 + omega_rc**2), rtol=1e-9)
    np.testing.assert_allclose(np.angle(out["v(out)"], deg=True), -np.degrees(np.arctan(omega_rc)), atol=1e-7)
    current = 2j * np.pi * freqs * 1e-6 / (1 + 1j * omega_rc)  # 1 / (R + 1/(j omega C)), in -> R1 -> C1 -> 0
    np.testing.assert_allclose(out["i(R1)"], current, rtol=1e-9)
    np.testing.assert_allclose(out["i(C1)"], current, rtol=1e-9)
    np.testing.assert_allclose(out["i(V1)"], -current, rtol=1e-9)  # through V1 from + to -


@_ngspice
def test_explicit_frequencies_are_the_ones_solved():
    wanted = np.array([3.0, 159.15494309189535, 12345.678])
    freqs, out = ngspice.run_ac(RC_LOWPASS, ["v(out)"], wanted)
    np.testing.assert_allclose(freqs, wanted, rtol=1e-15)
    np.testing.assert_allclose(out["v(out)"], 1 / (1 + 2j * np.pi * wanted * 1e-3), rtol=1e-12)


@_ngspice
def test_divider_op_has_spice_current_signs():
    netlist = """divider
V1 1 0 10
R1 1 2 1k
R2 0 2 3k
I1 2 3 1m
R3 3 0 2k
.end
"""
    signals = ["v(1)", "v(2)", "v(1,2)", "v(3)", "i(V1)", "i(R1)", "i(R2)", "i(I1)", "i(R3)"]
    op = ngspice.run_op(netlist, signals)
    # node 2: (10 - v)/1k = v/3k + 1m  ->  v = 6.75 V; I1 pushes 1 mA from 2 through itself into 3
    assert op["v(2)"] == pytest.approx(6.75, rel=1e-12)
    assert op["v(1,2)"] == pytest.approx(3.25, rel=1e-12)
    assert op["v(3)"] == pytest.approx(2.0, rel=1e-12)
    assert op["i(V1)"] == pytest.approx(-3.25e-3, rel=1e-12)  # V1 delivers power: negative
    assert op["i(R1)"] == pytest.approx(3.25e-3, rel=1e-12)
    assert op["i(R2)"] == pytest.approx(-2.25e-3, rel=1e-12)  # R2 is written from 0 to 2
    assert op["i(I1)"] == pytest.approx(1e-3, rel=1e-12)
    assert op["i(R3)"] == pytest.approx(1e-3, rel=1e-12)


@_ngspice
def test_currents_of_controlled_sources_keep_spice_sign():
    netlist = """controlled sources
V1 1 0 2
R1 1 0 1k
G1 2 0 1 0 1m
R2 2 0 1k
F1 3 0 V1 0.5
R3 3 0 1k
E1 4 0 1 0 3
R4 4 0 1k
H1 5 0 V1 1k
R5 5 0 1k
.end
"""
    signals = ["i(V1)", "i(G1)", "v(2)", "i(F1)", "v(3)", "i(E1)", "i(H1)", "v(5)"]
    op = ngspice.run_op(netlist, signals)
    assert op["i(V1)"] == pytest.approx(-2e-3, rel=1e-12)
    assert op["i(G1)"] == pytest.approx(2e-3, rel=1e-12) and op["v(2)"] == pytest.approx(-2.0, rel=1e-12)
    assert op["i(F1)"] == pytest.approx(-1e-3, rel=1e-12) and op["v(3)"] == pytest.approx(1.0, rel=1e-12)
    assert op["i(E1)"] == pytest.approx(-6e-3, rel=1e-12)  # E1 delivers 6 V into 1k
    assert op["v(5)"] == pytest.approx(-2.0, rel=1e-12) and op["i(H1)"] == pytest.approx(2e-3, rel=1e-12)


@_ngspice
def test_rc_step_response_is_one_minus_exp():
    netlist = """rc step
V1 in 0 PULSE(0 1 0 1n 1n 1 2)
R1 in out 1k
C1 out 0 1u
.tran 10u 5m
.end
"""
    time, out = ngspice.run_tran(netlist, ["v(out)", "i(C1)"], 10e-6, 5e-3)
    np.testing.assert_allclose(time, np.arange(501) * 10e-6, rtol=0, atol=1e-18)
    exact = 1 - np.exp(-time / 1e-3)
    np.testing.assert_allclose(out["v(out)"], exact, rtol=0, atol=2e-3)
    np.testing.assert_allclose(out["v(out)"][1:], exact[1:], rtol=0, atol=1e-5)  # the tight default
    np.testing.assert_allclose(out["i(C1)"][1:], (1 - exact[1:]) / 1e3, rtol=0, atol=1e-8)


@_ngspice
def test_tstart_and_uic_start_from_the_initial_condition():
    netlist = """rc discharge
R1 2 0 1k
C1 2 0 1u
.ic v(2)=1
.end
"""
    time, out = ngspice.run_tran(netlist, ["v(2)", "i(C1)", "i(R1)"], 20e-6, 3e-3, tstart=1e-3, uic=True)
    np.testing.assert_allclose(time, 1e-3 + np.arange(101) * 20e-6, rtol=1e-12)
    decay = np.exp(-time / 1e-3)
    np.testing.assert_allclose(out["v(2)"], decay, rtol=0, atol=1e-5)
    np.testing.assert_allclose(out["i(R1)"], decay / 1e3, rtol=0, atol=1e-8)
    # the .ic reached the split node of C1's sense source
    np.testing.assert_allclose(out["i(C1)"], -decay / 1e3, rtol=0, atol=1e-8)


@_ngspice
def test_dc_sweep_of_a_divider():
    netlist = "divider\nV1 1 0 0\nR1 1 2 1k\nR2 2 0 3k\n.end\n"
    values, out = ngspice.run_dc(netlist, ["v(2)", "i(R2)"], "V1", 0.0, 2.0, 0.5)
    np.testing.assert_allclose(values, [0, 0.5, 1, 1.5, 2], atol=1e-12)
    np.testing.assert_allclose(out["v(2)"], 0.75 * values, atol=1e-12)
    np.testing.assert_allclose(out["i(R2)"], 0.25e-3 * values, atol=1e-15)


def test_sense_sources_split_the_first_node_only_where_needed():
    netlist = "t\nV1 1 0 1\nR1 1 2 1k ; load\nC1 2 0 1u\nL1 2 0 1m\n.ic v(2)=0.5\n.tran 1u 1m\n.end\n"
    title, cards, probes = prepare_deck(netlist, ["i(R1)", "i(r1)", "i(C1)", "i(L1)", "i(V1)", "v(2,gnd)"])
    assert title == "t"
    assert "R1 netc_sense_r1 2 1k ; load" in cards and "C1 netc_sense_c1 0 1u" in cards
    assert "vnetc_sense_r1 1 netc_sense_r1 0" in cards and "vnetc_sense_c1 2 netc_sense_c1 0" in cards
    assert ".ic v(netc_sense_c1)=0.5" in cards and not any(c.startswith(".tran") for c in cards)
    assert sum(c.startswith("vnetc_sense_r1") for c in cards) == 1
    assert probes["i(R1)"] == probes["i(r1)"] == Probe("i(vnetc_sense_r1)")
    assert probes["i(L1)"] == Probe("i(l1)") and probes["i(V1)"] == Probe("i(v1)")
    assert probes["v(2,gnd)"] == Probe("v(2)", None)


def test_unknown_elements_and_signals_are_rejected():
    with pytest.raises(ValueError, match="no element"):
        prepare_deck(RC_LOWPASS, ["i(R9)"])
    with pytest.raises(ValueError, match="cannot read"):
        prepare_deck(RC_LOWPASS, ["p(out)"])


def test_opamp_extension_becomes_a_vcvs():
    netlist = "amp\nEA out 0 opamp 0 inv\nEB o2 0 OPAMP in 0 1e5 ; finite\nE3 a 0 b 0 2\n.end\n"
    assert ngspice.to_ngspice(netlist).splitlines() == [
        "amp",
        "EA out 0 0 inv 1e9",
        "EB o2 0 in 0 1e5",
        "E3 a 0 b 0 2",
        ".end",
    ]


@_ngspice
def test_inverting_amplifier_with_ideal_and_finite_opamps():
    netlist = """inverting amplifiers
V1 in 0 DC 1 AC 1
R1 in inv 1k
R2 inv out 10k
E1 out 0 opamp 0 inv
R3 in inv2 1k
R4 inv2 out2 10k
E2 out2 0 opamp 0 inv2 100
.end
"""
    op = ngspice.run_op(netlist, ["v(out)", "v(out2)", "i(E1)"])
    assert op["v(out)"] == pytest.approx(-10.0 / (1 + 11 / 1e9), rel=1e-12)  # the ideal op-amp's 1e9
    assert op["v(out2)"] == pytest.approx(-10.0 / (1 + 11 / 100), rel=1e-12)
    assert op["i(E1)"] == pytest.approx(1e-3, rel=1e-8)  # the input current flows through R2 into out


@_ngspice
def test_node_names_are_case_insensitive_and_gnd_is_ground():
    netlist = "names\n* a comment\nV1 IN gnd 1\nR1 IN Mid 1k\n+ ; continued\nR2 Mid GND 1k\n.end\n"
    op = ngspice.run_op(netlist, ["v(in)", "v(MID)", "v(Mid,gnd)", "i(R2)"])
    assert op == pytest.approx({"v(in)": 1.0, "v(MID)": 0.5, "v(Mid,gnd)": 0.5, "i(R2)": 0.5e-3}, rel=1e-12)


@_ngspice
def test_failures_raise_with_ngspice_output():
    floating = "floating\nV1 1 0 1\nR1 1 2 1k\nC1 2 3 1u\nC2 3 0 1u\n.end\n"
    with pytest.raises(ngspice.NgspiceError, match="singular matrix"):
        ngspice.run_op(floating, ["v(3)"])
    with pytest.raises(ngspice.NgspiceError, match="unknown subckt"):
        ngspice.run_op("bad\nV1 1 0 1\nX1 1 0 nosuch\nR1 1 0 1k\n.end\n", ["v(1)"])
    with pytest.raises(ngspice.NgspiceError, match="no vector v\\(nowhere\\)"):
        ngspice.run_op(RC_LOWPASS, ["v(nowhere)"])


@_ngspice
def test_timed_returns_a_median_wall_time(tmp_path):
    path = tmp_path / "rc.cir"
    path.write_text(RC_LOWPASS)
    seconds = ngspice.timed(path, [".ac dec 100 1 1e6"], repeat=3)
    assert 0 < seconds < 10


@_ngspice
@pytest.mark.parametrize("seed", range(20))
def test_generated_circuits_run_in_ngspice_and_match_a_dense_mna(seed):
    circuit = generate(seed, n_nodes=2 + seed % 5, degenerate=DEGENERATE[: seed % 5])
    op = ngspice.run_op(circuit.text, circuit.signals)
    assert all(np.isfinite(value) for value in op.values())
    freqs, out = ngspice.run_ac(circuit.text, circuit.signals, ("dec", 5, 1.0, 1e7))
    expected = dense_mna.ac_response(circuit.parts, freqs, circuit.signals)
    for kind in "vi":  # some signals are identically zero: compare on the scale of their kind
        names = [s for s in circuit.signals if s[0] == kind]
        scale = max(np.abs(expected[s]).max() for s in names)
        for name in names:
            np.testing.assert_allclose(out[name], expected[name], rtol=0, atol=1e-7 * scale, err_msg=name)


@_ngspice
def test_generated_pulse_circuit_runs_in_transient():
    circuit = generate(3, n_nodes=4, pulse=True)
    tstop = 5 * circuit.time_scale
    time, out = ngspice.run_tran(circuit.text, [f"v({n})" for n in circuit.nodes], tstop / 200, tstop)
    assert len(time) == 201 and all(np.all(np.isfinite(v)) for v in out.values())
    assert "PULSE(" in next(p.card for p in circuit.parts if p.name == circuit.input)


@given(circuits(min_nodes=2, max_nodes=6, degenerate=DEGENERATE))
def test_expected_order_is_the_degree_of_the_mna_pencil(circuit):
    assert circuit.expected_order == len(circuit.poles)
    assert np.all(circuit.poles.real < 0)


def test_generator_is_deterministic_and_well_formed():
    first, again = generate(11, n_nodes=5), generate(11, n_nodes=5)
    assert first.text == again.text
    lines = first.text.splitlines()
    assert lines[0] == "random linear circuit for netc tests" and lines[-1] == ".end"
    assert {p.kind for p in first.parts} == set("RCLKEFGHVI")
    assert first.expected_order == first.n_capacitors + first.n_inductors  # no degenerate structure asked
    degenerate = generate(11, n_nodes=5, kinds=("R", "C", "L", "V"), degenerate=DEGENERATE)
    # at least a loop per capacitor structure, exactly a cutset per inductor one (series, star, I-L)
    assert degenerate.expected_order <= degenerate.n_capacitors + degenerate.n_inductors - 2 - 3
    assert generate(11, n_nodes=5, perfect_coupling=True).expected_order is None
