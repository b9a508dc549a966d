"""The linear commands on non-linear circuits: each works on the small-signal model and says so."""

import json

import numpy as np
import pytest

import netc
from netc.cli import main
from netc.compiler.linearize import NOTE

DECK = (
    "diode stage\nV1 1 0 DC 2 AC 1\nR1 1 2 1k\nD1 2 0 dm\nR2 2 3 1k\nC2 3 0 1n\n.model dm D(IS=1e-14 CJO=2p TT=10n)\n"
)


def run(capsys, *argv):
    status = main([str(a) for a in argv])
    captured = capsys.readouterr()
    return status, captured.out, captured.err


@pytest.fixture
def deck(tmp_path):
    path = tmp_path / "d.cir"
    path.write_text(DECK)
    return path


@pytest.mark.parametrize(
    "argv",
    [
        ["compile"], ["tf"], ["impedance", "2"], ["ac", "--sweep", "dec 2 1 10"], ["ode", "--output", "v(3)"],
        ["realize", "--output", "v(3)"], ["discretize", "--ts", "1e-9", "--method", "zoh"],
    ],
)  # fmt: skip
def test_the_linear_commands_work_on_the_small_signal_model(deck, capsys, argv):
    command, *rest = argv
    status, out, err = run(capsys, command, deck, *rest)
    assert status == 0 and "Traceback" not in err, err
    assert out


def test_compile_json_has_the_operating_point_and_the_note(deck, capsys):
    status, out, _ = run(capsys, "compile", deck, "--format", "json")
    data = json.loads(out)
    op = netc.operating_point(netc.load(deck))
    assert status == 0 and NOTE in data["notes"]
    assert data["operating_point"] == {k: pytest.approx(v, rel=1e-15) for k, v in op.items()}
    assert data["states"] == ["v_D1", "v_C2"]


def test_compile_text_says_it_is_linearized(deck, capsys):
    _, out, _ = run(capsys, "compile", deck)
    assert f"note: {NOTE}" in out


def test_the_diode_stage_matches_its_closed_form(deck):
    """A = [[-(1/R1 + 1/R2 + gd)/Cd, 1/(R2 Cd)], [1/(R2 C2), -1/(R2 C2)]] with gd and Cd = CJ + TT gd' at the op."""
    model = netc.compile(netc.load(deck))
    op = netc.operating_point(netc.load(deck))
    gd, cd = op["@d1[gd]"], op["@d1[cd]"]
    r1 = r2 = 1e3
    c2 = 1e-9
    expected = [[-(1 / r1 + 1 / r2 + gd) / cd, 1 / (r2 * cd)], [1 / (r2 * c2), -1 / (r2 * c2)]]
    np.testing.assert_allclose(model.A, expected, rtol=1e-9)
    np.testing.assert_allclose(model.B, [[1 / (r1 * cd)], [0.0]], rtol=1e-9)


def test_batch_compiles_and_solves_a_non_linear_deck(tmp_path, capsys):
    folder = tmp_path / "lab"
    folder.mkdir()
    (folder / "d.cir").write_text(DECK)
    status, _, _ = run(capsys, "batch", folder, "--out", tmp_path / "out", "--analyses", "compile,tf,op", "--jobs", "1")
    result = json.loads((tmp_path / "out" / "d.cir.json").read_text())
    op = netc.operating_point(netc.parse(DECK))
    assert status == 0 and result["status"] == "ok"
    assert result["op"]["@d1[id]"] == pytest.approx(op["@d1[id]"], rel=1e-15)  # the diode's, not the small-signal's
    assert result["compile"]["operating_point"]["v(2)"] == pytest.approx(op["v(2)"], rel=1e-15)
    assert NOTE in result["compile"]["notes"]


def test_a_held_compilation_gives_the_non_linear_operating_point():
    held = netc.compilation(netc.parse(DECK))
    assert held.linearization is not None
    direct = netc.operating_point(netc.parse(DECK))
    assert 0.5 < direct["v(2)"] < 0.8  # a forward silicon junction, not the small-signal circuit's 0 V
    assert netc.operating_point(held) == direct
    # the transient of a held compilation simulates the circuit itself, not its small-signal model
    time, responses = netc.transient(held, tstep=1e-9, tstop=1e-7)[:2]
    direct_time, direct_responses = netc.transient(netc.parse(DECK), tstep=1e-9, tstop=1e-7)[:2]
    assert np.array_equal(time, direct_time) and responses.keys() == direct_responses.keys()
    assert all(np.array_equal(responses[s], direct_responses[s]) for s in responses)
    assert 0.5 < responses["v(3)"][-1] < 0.8  # C2 charged to the junction's forward voltage


@pytest.mark.parametrize(
    "argv",
    [
        ["tf"], ["impedance", "2"], ["ac", "--sweep", "dec 1 1 10"], ["ode", "--output", "v(3)"],
        ["realize", "--output", "v(3)"], ["discretize", "--ts", "1e-9", "--method", "zoh"],
        ["discretize", "--ts", "1e-9", "--method", "tustin", "--input", "V1", "--output", "v(3)"],
    ],
)  # fmt: skip
def test_the_linear_commands_say_they_are_linearized(deck, capsys, argv):
    command, *rest = argv
    assert run(capsys, command, deck, *rest)[0] == 0
    assert run(capsys, command, deck, *rest)[1].startswith(f"note: {NOTE}\n")
    status, out, _ = run(capsys, command, deck, *rest, "--format", "json")
    assert status == 0 and NOTE in json.loads(out)["notes"]


def test_a_linear_circuit_carries_no_linearization_note(tmp_path, capsys):
    path = tmp_path / "rc.cir"
    path.write_text("rc\nV1 1 0 AC 1\nR1 1 2 1k\nC1 2 0 1u\n")
    status, out, _ = run(capsys, "tf", path, "--format", "json")
    assert status == 0 and "notes" not in json.loads(out)
