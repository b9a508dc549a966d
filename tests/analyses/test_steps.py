"""``.step`` cards and ``--param``: every step equals a run of the netlist edited to that value."""

from __future__ import annotations

import json

import numpy as np
import pytest

import netc
from netc.netlist.preprocess import Card
from netc.netlist.steps import read_param_option, read_step_card
from tests.cli.running import run

RC = """rc low-pass
.param rr=1k
V1 1 0 DC 2 AC 1
R1 1 2 {rr}
C1 2 0 1u
R2 2 0 10k
.ac dec 5 10 10k
.tran 0.1m 1m
.print v(2)
"""


def _card(text):
    return read_step_card(Card(text, "deck.cir", 7, 1))


@pytest.mark.parametrize(
    "text, values",
    [(".step param R 1k 3k 1k", [1e3, 2e3, 3e3]), (".step R1 5 1 -2", [5.0, 3.0, 1.0]),
     (".step param R list 1 2 5", [1.0, 2.0, 5.0]), (".step temp list 0 27", [0.0, 27.0]),
     (".step oct param c 1 8 1", [1.0, 2.0, 4.0, 8.0]), (".step lin param x 0 1 0.5", [0.0, 0.5, 1.0])],
)  # fmt: skip
def test_step_card_forms_give_ltspice_values(text, values):
    assert list(_card(text).values) == pytest.approx(values, rel=1e-15)


def test_a_decade_step_takes_its_points_per_decade():
    # 2 per decade from 1k to 100k: 1k, 10^3.5, 10k, 10^4.5, 100k
    assert list(_card(".step dec param R 1k 100k 2").values) == pytest.approx(10 ** np.arange(3, 5.01, 0.5))


@pytest.mark.parametrize(
    "text, values",
    [("R=1k,2k,5k", [1e3, 2e3, 5e3]), ("R=1k:3k:1k", [1e3, 2e3, 3e3]), ("R=dec:1k:1meg:1", [1e3, 1e4, 1e5, 1e6]),
     ("R=oct:1:4:1", [1.0, 2.0, 4.0])],
)  # fmt: skip
def test_param_option_values(text, values):
    assert list(read_param_option(text).values) == pytest.approx(values, rel=1e-15)


@pytest.mark.parametrize("text", ["R", "R=", "=1k", "R=1k:2k", "R=a,b", "R=dec:0:1k:5", "R=1k:2k:0"])
def test_an_unreadable_param_option_is_a_value_error(text):
    with pytest.raises(ValueError):
        read_param_option(text)


@pytest.mark.parametrize("card", [".step", ".step param R 1k 2k", ".step param R 1k 2k x", ".step param R 2k 1k 1k"])
def test_a_bad_step_card_is_a_positioned_error(card):
    with pytest.raises(netc.NetlistError) as caught:
        netc.parse(RC + card + "\n")
    assert caught.value.diagnostics[-1].span.line == RC.count("\n") + 1


def _json(capsys, path, *argv):
    status, out, err = run(capsys, *argv[:1], path, *argv[1:], "--format", "json")
    assert status == 0, err
    return json.loads(out)


@pytest.mark.parametrize("command", ["op", "ac", "tran", "tf", "compile"])
def test_each_step_equals_a_run_of_the_edited_deck_exactly(capsys, tmp_path, command):
    path = tmp_path / "rc.cir"
    path.write_text(RC)
    stepped = _json(capsys, path, command, "--param", "rr=2k,5k", "--param", "V1=1,3")
    points = [(2e3, 1.0), (5e3, 1.0), (2e3, 3.0), (5e3, 3.0)]  # the first option varies fastest
    assert [s["params"] for s in stepped["steps"]] == [{"rr": r, "V1": v} for r, v in points]
    for step, (r, v) in zip(stepped["steps"], points):
        edited = tmp_path / "edited.cir"
        edited.write_text(RC.replace(".param rr=1k", f".param rr={r!r}").replace("DC 2", f"DC {v!r}"))
        alone = _json(capsys, edited, command)
        assert {k: step[k] for k in alone} == alone


@pytest.mark.parametrize("command", ["noise", "sens"])
def test_noise_and_sens_steps_equal_runs_of_the_edited_deck_exactly(capsys, tmp_path, command):
    deck = RC + ".noise v(2) V1 dec 5 10 10k\n.sens v(2)\n"
    path = tmp_path / "rc.cir"
    path.write_text(deck)
    stepped = _json(capsys, path, command, "--param", "rr=2k,5k")
    assert [s["params"] for s in stepped["steps"]] == [{"rr": 2e3}, {"rr": 5e3}]
    for step, r in zip(stepped["steps"], (2e3, 5e3)):
        edited = tmp_path / "edited.cir"
        edited.write_text(deck.replace(".param rr=1k", f".param rr={r!r}"))
        alone = _json(capsys, edited, command)
        assert {k: step[k] for k in alone} == alone
    if command == "noise":  # and the steps differ as the resistor's thermal noise says they must
        totals = [step["contribution_totals"]["R1"] for step in stepped["steps"]]
        assert totals[0] != totals[1]


def test_step_cards_define_their_parameter_and_nest_first_fastest(capsys, tmp_path):
    path = tmp_path / "rc.cir"
    path.write_text(RC.replace(".param rr=1k", "") + ".step param rr list 1k 2k\n.step temp list 0 50\n")
    data = _json(capsys, path, "op")
    assert [s["params"] for s in data["steps"]] == [
        {"rr": 1e3, "temp": 0.0}, {"rr": 2e3, "temp": 0.0}, {"rr": 1e3, "temp": 50.0}, {"rr": 2e3, "temp": 50.0}
    ]  # fmt: skip
    # v(2) = 2 * 10k / (rr + 10k)
    assert [s["v(2)"] for s in data["steps"]] == pytest.approx([2e4 / 11e3, 2e4 / 12e3] * 2, rel=1e-12)


def test_param_option_replaces_a_step_card_of_the_same_name(capsys, tmp_path):
    path = tmp_path / "rc.cir"
    path.write_text(RC + ".step param rr list 1k 2k\n")
    data = _json(capsys, path, "op", "--param", "RR=4k")
    assert [s["params"] for s in data["steps"]] == [{"RR": 4e3}]


def test_stepping_a_capacitor_or_an_unknown_name_is_misuse(capsys, tmp_path):
    path = tmp_path / "rc.cir"
    path.write_text(RC)
    for option, message in (("C1=1u,2u", "write its value as a .param"), ("nothing=1,2", "no .param")):
        with pytest.raises(SystemExit) as exited:
            run(capsys, "op", path, "--param", option)
        assert exited.value.code == 2 and message in capsys.readouterr().err


def test_a_step_card_of_an_unknown_name_is_a_positioned_error(capsys, tmp_path):
    path = tmp_path / "rc.cir"
    path.write_text(RC + ".step C1 list 1u 2u\n")
    status, _, err = run(capsys, "op", path)
    assert status == 1 and "rc.cir:10:1: error: .step: C1 is a capacitor" in err


def test_text_output_names_each_step(capsys, tmp_path):
    path = tmp_path / "rc.cir"
    path.write_text(RC)
    status, out, _ = run(capsys, "op", path, "--param", "rr=1k,2k")
    assert status == 0 and "step 1/2: rr=1000" in out and "step 2/2: rr=2000" in out


def test_ac_steps_reuse_the_structure_and_equal_the_edited_decks():
    deck = netc.deck(text=RC)
    freqs = np.logspace(1, 4, 13)
    points = [{"rr": 500.0}, {"rr": 3e3}, {"R2": 2e3}, {"rr": 2e3, "V1": 5.0}]
    _, steps = netc.ac_steps(deck, points, freqs=freqs, outputs=["v(2)", "i(C1)"])
    for point, responses in steps:
        text = RC.replace(".param rr=1k", f".param rr={point.get('rr', 1e3)!r}")
        text = text.replace("R2 2 0 10k", f"R2 2 0 {point.get('R2', 1e4)!r}")
        _, alone = netc.ac(netc.parse(text), freqs, outputs=["v(2)", "i(C1)"])
        for signal in alone:
            np.testing.assert_allclose(responses[signal], alone[signal], rtol=1e-12, atol=1e-18)


def test_ac_steps_default_to_the_step_cards_and_the_ac_line():
    deck = netc.deck(text=RC + ".step param rr list 1k 2k\n")
    freqs, steps = netc.ac_steps(deck, outputs=["v(2)"])
    assert freqs.size == 16 and [p for p, _ in steps] == [{"rr": 1e3}, {"rr": 2e3}]


def test_plot_overlays_the_steps_one_trace_per_signal_and_step(capsys, tmp_path, monkeypatch):
    pytest.importorskip("matplotlib")
    from netc import plots

    drawn = {}

    def spy(freqs, responses, path, *, title=None):
        drawn.update(freqs=freqs, responses=responses, path=path)
        return plots.time_plot(freqs, {k: abs(v) for k, v in responses.items()}, path, title=title)

    monkeypatch.setattr(plots, "bode", spy)
    path = tmp_path / "rc.cir"
    path.write_text(RC)
    status, out, _ = run(capsys, "ac", path, "--param", "rr=1k,2k", "--plot", tmp_path / "bode.png")
    assert status == 0 and (tmp_path / "bode.png").stat().st_size > 0 and out == ""  # --plot alone: no table
    status, out, _ = run(capsys, "ac", path, "--param", "rr=1k,2k", "--plot", tmp_path / "bode.png", "--format", "text")
    assert status == 0 and "step 2/2" in out
    assert list(drawn["responses"]) == ["v(2) [rr=1000]", "v(2) [rr=2000]"]
    _, alone = netc.ac(netc.parse(RC.replace("rr=1k", "rr=2k")), drawn["freqs"], outputs=["v(2)"])
    np.testing.assert_array_equal(drawn["responses"]["v(2) [rr=2000]"], alone["v(2)"])


def test_plot_with_steps_of_a_command_without_an_overlay_is_misuse(capsys, tmp_path):
    path = tmp_path / "rc.cir"
    path.write_text(RC)
    with pytest.raises(SystemExit) as exited:
        run(capsys, "tf", path, "--param", "rr=1k,2k", "--plot", tmp_path / "pz.png")
    assert exited.value.code == 2
