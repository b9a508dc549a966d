"""``.dc`` sweeps of sources, resistors, TEMP and parameters, one or two nested, against ngspice 39."""

from __future__ import annotations

import json

import numpy as np
import pytest

import netc
from netc.netlist.circuit import DcSweep
from netc.netlist.values import read_number
from tests.cli.running import run
from tests.support import ngspice

needs_ngspice = pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")

# a divider loaded by a current source and a VCVS, a tc1 resistor for TEMP sweeps
DECK = """dc sweeps
.param rv=1k
V1 1 0 1
V2 3 0 0
I1 0 2 1m
R1 1 2 {rv}
R2 2 3 1k tc1=0.01
E1 4 0 2 0 3
R3 4 5 2k
R4 5 0 500
"""
SIGNALS = ["v(2)", "v(5)", "i(V1)", "i(V2)"]


def _ngspice_dc(text: str, command: str) -> dict[str, np.ndarray]:
    """ngspice's ``dc COMMAND`` (one or two sweeps, as on a .dc card) of SIGNALS, flattened outer-major."""
    name, *rest = command.split()
    start, stop, step = (read_number(v).value for v in rest[-3:])
    source = " ".join([name, *rest[:-3]])  # a nested command's inner sweep rides before the outer one
    _, values = ngspice.run_dc(text, SIGNALS, source, start, stop, step)
    return values


@needs_ngspice
@pytest.mark.parametrize(
    "card",
    [".dc V1 0 2 0.25", ".dc I1 -1m 1m 0.5m", ".dc R1 1k 3k 500", ".dc TEMP -20 80 25",
     ".dc V1 0 2 1 V2 0 1 0.5", ".dc R2 1k 2k 500 I1 0 1m 1m", ".dc TEMP 0 50 25 R1 1k 2k 1k"],
)  # fmt: skip
def test_dc_sweep_matches_ngspice(card):
    ckt = netc.deck(text=DECK + card + "\n")
    result = netc.dc_sweep(ckt, outputs=SIGNALS)
    expected = _ngspice_dc(DECK, card[4:])
    for signal in SIGNALS:
        got = result.outputs[signal].ravel()
        np.testing.assert_allclose(got, expected[signal], rtol=1e-6, atol=1e-12, err_msg=signal)


def test_nested_sweep_runs_the_first_inside_the_second():
    # .dc V1 0 2 1 V2 0 1 1 on v(2) of the divider: v(2) = (V1 + V2)/2 + I1 * 500 (R1 = R2 = 1k)
    ckt = netc.parse(DECK + ".dc V1 0 2 1 V2 0 1 1\n")
    sweep = ckt.analyses[0]
    assert (sweep.source, sweep.sweep2.source) == ("V1", "V2")
    result = netc.dc_sweep(ckt, outputs=["v(2)"])
    v1, v2 = np.meshgrid([0.0, 1.0, 2.0], [0.0, 1.0])
    np.testing.assert_allclose(result.outputs["v(2)"], (v1 + v2) / 2 + 0.5, rtol=1e-12)


def test_param_sweep_equals_runs_of_the_edited_deck():
    result = netc.dc_sweep(netc.deck(text=DECK), sweep="rv 1k 4k 1k", outputs=SIGNALS)
    for k, value in enumerate([1e3, 2e3, 3e3, 4e3]):
        edited = netc.operating_point(netc.parse(DECK.replace(".param rv=1k", f".param rv={value:g}")))
        for signal in SIGNALS:
            assert result.outputs[signal][k] == pytest.approx(edited[signal], rel=1e-12, abs=1e-15)


def test_resistor_sweep_solves_as_a_fresh_circuit_would():
    ckt = netc.parse(DECK)
    result = netc.dc_sweep(ckt, sweep="R4 100 1k 300", outputs=["v(5)"])
    # v(5) = 3 v(2) R4 / (2k + R4), v(2) from the divider: (1 + 0)/2 + 1m * 500 = 1
    r4 = np.array([100.0, 400.0, 700.0, 1000.0])
    np.testing.assert_allclose(result.outputs["v(5)"], 3 * 1.0 * r4 / (2e3 + r4), rtol=1e-12)


def test_a_sweep_of_temperature_needs_the_deck():
    with pytest.raises(netc.CircuitError, match="build again"):
        netc.dc_sweep(netc.parse(DECK + ".dc TEMP 0 50 25\n"))


@pytest.mark.parametrize(
    "card, message",
    [(".dc R1 0 5 1", "resistance must be positive"), (".dc nothing 0 5 1", "not an independent source"),
     (".dc V1 0 5 0", "does not lead"), (".dc V1 0 5 1 nothing 0 1 1", "not an independent source")],
)  # fmt: skip
def test_a_bad_dc_card_is_a_positioned_error(card, message):
    with pytest.raises(netc.NetlistError, match=message) as caught:
        netc.parse(DECK + card + "\n")
    assert caught.value.diagnostics[-1].span.line == DECK.count("\n") + 1


def test_a_floating_node_at_a_sweep_point_is_a_positioned_error():
    with pytest.raises(netc.CircuitError, match="DC path|no DC") as caught:
        netc.dc_sweep(netc.parse("t\nV1 1 0 1\nR1 1 0 1k\nC1 1 2 1u\nC2 2 0 1u\n.dc V1 0 1 1\n"))
    assert all(d.span is not None for d in caught.value.diagnostics)


def test_dc_command_json_has_the_contract_shape(capsys, tmp_path):
    path = tmp_path / "d.cir"
    path.write_text(DECK + ".dc V1 0 1 1 V2 0 1 1\n.print dc v(2)\n")
    status, out, _ = run(capsys, "dc", path, "--format", "json")
    data = json.loads(out)
    assert status == 0
    assert data["sweep"] == {"name": "V1", "values": [0.0, 1.0]}
    assert data["sweep2"] == {"name": "V2", "values": [0.0, 1.0]}
    assert data["outputs"]["v(2)"] == [[0.5, 1.0], [1.0, 1.5]]  # (V1 + V2)/2 + 0.5


def test_dc_command_sweeps_a_parameter_from_the_command_line(capsys, tmp_path):
    path = tmp_path / "d.cir"
    path.write_text(DECK)
    status, out, _ = run(capsys, "dc", path, "--sweep", "param rv 1k 3k 1k", "--output", "v(2)", "--format", "csv")
    assert status == 0
    lines = out.splitlines()
    assert lines[0] == "rv,v(2)"
    # v(2) = (R2 V1 + R1 V2)/(R1 + R2) + I1 R1 R2/(R1 + R2) with R2 = 1k, V1 = 1, V2 = 0, I1 = 1m
    expected = [1e3 / (r + 1e3) + 1e-3 * r * 1e3 / (r + 1e3) for r in (1e3, 2e3, 3e3)]
    assert [float(line.split(",")[1]) for line in lines[1:]] == pytest.approx(expected, rel=1e-12)


def test_dc_command_without_a_sweep_is_refused(capsys, tmp_path):
    path = tmp_path / "d.cir"
    path.write_text(DECK)
    status, _, err = run(capsys, "dc", path)
    assert status == 1 and ".dc" in err and ":1:1:" in err


def test_dc_command_with_an_unreadable_sweep_is_misuse(capsys, tmp_path):
    path = tmp_path / "d.cir"
    path.write_text(DECK)
    with pytest.raises(SystemExit) as exited:
        run(capsys, "dc", path, "--sweep", "V1 0 1")
    assert exited.value.code == 2 and "NAME START STOP STEP" in capsys.readouterr().err


def test_op_on_a_deck_with_a_dc_sweep_warns_and_names_netc_dc(capsys, tmp_path):
    path = tmp_path / "d.cir"
    path.write_text(DECK + ".dc V1 0 1 1\n")
    status, _, err = run(capsys, "op", path)
    assert status == 0 and "netc dc" in err and "d.cir:11:1: warning" in err


def test_the_sweep_values_are_those_of_the_card():
    (sweep,) = netc.parse(DECK + ".dc R1 1k 2k 250\n").analyses
    assert sweep == DcSweep("R1", 1e3, 2e3, 250.0, kind="resistor")
    assert netc.dc_sweep(netc.parse(DECK), sweep=sweep).values.tolist() == [1e3, 1250.0, 1500.0, 1750.0, 2e3]


# a diode clamp and an NPN stage: each point is a Newton solve, as ngspice's .dc makes it
NONLINEAR = """non-linear dc sweep
V1 1 0 0
R1 1 2 1k
D1 2 0 dmod
R2 1 3 100k
Q1 4 3 0 qmod
RC 5 4 2k
VCC 5 0 5
.model dmod d is=1e-14 n=1.5 rs=10
.model qmod npn is=1e-15 bf=120 vaf=60
.options reltol=1e-9 vntol=1e-12 abstol=1e-15
"""


@needs_ngspice
def test_a_non_linear_sweep_matches_ngspice_at_every_point():
    signals = ["v(2)", "v(4)", "i(V1)"]
    ckt = netc.parse(NONLINEAR + ".dc V1 -1 3 0.25\n")
    result = netc.dc_sweep(ckt, outputs=signals)
    _, expected = ngspice.run_dc(NONLINEAR, signals, "V1", -1.0, 3.0, 0.25)
    for signal in signals:
        np.testing.assert_allclose(result.outputs[signal], expected[signal], rtol=1e-6, atol=1e-9, err_msg=signal)
