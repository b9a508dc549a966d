"""``.tf`` and ``.pz`` cards: ``netc tf``'s defaults and ngspice's ``.tf`` quantities, against closed forms and ngspice 39."""

from __future__ import annotations

import json

import numpy as np
import pytest

import netc
from netc.analyses_api import dc_transfers, transfer_defaults
from netc.cli import main
from tests.support import ngspice
from tests.support.circuits import generate

needs_ngspice = pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")

LADDER = ["V1 1 0 dc 2 ac 1", "R1 1 2 1k", "R2 2 0 3k", "L1 2 3 1m", "R3 3 0 6k", "C1 3 0 1u"]


def _quantities(text: str):
    circuit, inputs, outputs, _ = transfer_defaults(netc.parse(text))
    functions = netc.transfer_functions(circuit, inputs=inputs, outputs=outputs)
    return functions, dc_transfers(circuit, functions)


def test_tf_card_sets_the_pair_and_gives_gain_and_resistances_by_hand():
    functions, [q] = _quantities("t\n" + "\n".join(LADDER) + "\n.tf v(3) V1\n")
    assert [(h.input, h.output) for h in functions] == [("V1", "v(3)")]
    # DC: L1 shorted, C1 open; gain R2||R3 / (R1 + R2||R3); R_in = R1 + R2||R3; R_out = R3 || R2 || R1
    assert q.dc_gain == pytest.approx(2000 / 3000, rel=1e-12)
    assert q.input_resistance == pytest.approx(3000, rel=1e-12)
    assert q.output_resistance == pytest.approx(1 / (1 / 6e3 + 1 / 3e3 + 1 / 1e3), rel=1e-12)
    assert set(q.ngspice) == {"transfer_function", "output_impedance_at_v(3)", "v1#input_impedance"}


def test_a_current_source_input_and_a_current_output_follow_ngspice_conventions():
    cards = "t\nV1 1 0 2\nR1 1 2 1k\nR2 2 0 3k\nI1 0 2 1m\n.tf i(V1) I1\n"
    _, [q] = _quantities(cards)
    assert q.input_resistance == pytest.approx(750, rel=1e-12)  # R1 || R2 across I1, V1 shorted
    assert q.dc_gain == pytest.approx(0.75, rel=1e-12)  # v(2)/R1 flows from node 2 into V1's + node and through it
    assert q.output_resistance == 1e20  # ngspice floors i(V1) at 1e-20 A before 1/i: a negative one reads 1e20


def test_pz_card_uses_the_source_across_its_input_or_adds_one():
    functions, _ = _quantities("t\n" + "\n".join(LADDER) + "\n.pz 1 0 3 0 vol pz\n")
    assert [(h.input, h.output) for h in functions] == [("V1", "v(3)")]
    circuit, inputs, outputs, _ = transfer_defaults(
        netc.parse("t\nR1 1 0 1k\nC1 1 2 1u\nR2 2 0 2k\n.pz 1 0 2 0 cur pz\n")
    )
    assert inputs == ["pz_input"] and outputs == ["v(2)"] and circuit.element("pz_input").kind == "isource"
    [h] = netc.transfer_functions(circuit, inputs=inputs, outputs=outputs)
    # Z21 = R1 R2 C s / (1 + (R1 + R2) C s): a zero at 0, a pole at -1/((R1 + R2) C)
    np.testing.assert_allclose(h.poles, [-1 / 3e-3], rtol=1e-12)
    np.testing.assert_allclose(h.zeros, [0.0], atol=1e-9)


def test_several_tf_cards_give_each_pair_as_ngspice_runs_each():
    text = "t\n" + "\n".join(LADDER) + "\nI2 0 2 0 ac 1\n.tf v(3) V1\n.tf v(3) I2\n"
    functions, quantities = _quantities(text)
    assert [(h.input, h.output) for h in functions] == [("V1", "v(3)"), ("I2", "v(3)")]
    assert quantities[1].input_resistance == pytest.approx(1 / (1 / 1e3 + 1 / 3e3 + 1 / 6e3), rel=1e-12)


def test_another_simulators_pz_form_is_refused_with_a_hint():
    with pytest.raises(netc.NetlistError, match="another simulator's"):
        netc.parse("t\nV1 1 0 1\nR1 1 0 1k\n.pz v(1) V1\n")


def test_command_line_options_win_over_the_cards(tmp_path, capsys):
    path = tmp_path / "deck.cir"
    path.write_text("t\n" + "\n".join(LADDER) + "\n.tf v(3) V1\n")
    assert main(["tf", str(path), "--format", "json"]) == 0
    [entry] = json.loads(capsys.readouterr().out)["transfer_functions"]
    assert entry["output"] == "v(3)" and entry["dc_gain"] == pytest.approx(2 / 3, rel=1e-12)
    assert entry["ngspice"]["v1#input_impedance"] == pytest.approx(3000, rel=1e-12)
    assert main(["tf", str(path), "--output", "v(2)", "--format", "json"]) == 0
    [entry] = json.loads(capsys.readouterr().out)["transfer_functions"]
    assert entry["output"] == "v(2)" and entry["dc_gain"] == pytest.approx(1 - 1000 / 3000, rel=1e-12)
    assert main(["tf", str(path)]) == 0
    assert "output_impedance_at_v(3) = 666.666" in capsys.readouterr().out


def test_a_deck_without_the_cards_keeps_its_tf_json():
    path_text = "t\n" + "\n".join(LADDER) + "\n"
    functions, _ = _quantities(path_text)
    assert {h.output for h in functions} == {"v(1)", "v(2)", "v(3)"}


def test_malformed_cards_are_positioned_errors():
    with pytest.raises(netc.NetlistError, match=r"<string>:2:5: error: \.tf: no node 'x9' in the circuit"):
        netc.parse("t\n.tf v(x9) V1\nV1 1 0 1\nR1 1 0 1k\n")
    with pytest.raises(netc.NetlistError, match=r"<string>:4:13: error: \.pz: the input is 'vol' or 'cur'"):
        netc.parse("t\nV1 1 0 1\nR1 1 0 1k\n.pz 1 0 1 0 amp pz\n")


# -- against ngspice ---------------------------------------------------------------------

TF_DECKS = {
    "ladder": (LADDER, "v(3)", "V1"),
    "difference output": (["V1 1 0 dc 2", "R1 1 2 1k", "R2 2 0 3k", "R3 2 3 2k", "R4 3 0 1k"], "v(2,3)", "V1"),
    "current in, current out": (["V1 1 0 2", "R1 1 2 1k", "R2 2 0 3k", "E1 4 0 2 0 5", "R4 4 5 100",
                                 "V2 5 0 0", "I1 0 2 1m"], "i(V2)", "I1"),
}  # fmt: skip
for _seed in (3, 11, 19):
    _deck = generate(_seed, n_nodes=4, kinds=("R", "E", "F", "G", "H", "V", "I", "C", "L"))
    TF_DECKS[f"random {_seed}"] = (_deck.text.splitlines()[1:-1], f"v({_deck.nodes[-1]})", _deck.input)


@pytest.mark.ngspice
@needs_ngspice
@pytest.mark.parametrize("name", TF_DECKS)
def test_tf_quantities_match_ngspice(name):
    cards, output, source = TF_DECKS[name]
    run = ngspice.run_deck("tf deck", cards, [f"tf {output} {source}"])
    assert run.failure is None, run.stderr
    [(_, vectors)] = run.plots
    _, [q] = _quantities("deck\n" + "\n".join(cards) + f"\n.tf {output} {source}\n")
    for key, value in q.ngspice.items():
        assert value == pytest.approx(vectors[f"v({key})"][0], rel=1e-6, abs=1e-12), key


PZ_DECKS = {
    "rc ladder, voltage input": (["V1 1 0 dc 0 ac 1", "R1 1 2 1k", "C1 2 0 1u", "R2 2 3 1k", "C2 3 0 100n"],
                                 "1 0 3 0 vol pz"),
    "current input across no source": (["R1 1 0 1k", "C1 1 2 1u", "R2 2 0 2k", "C2 2 0 10n"], "1 0 2 0 cur pz"),
    "bridged t, zeros only": (["V1 1 0 ac 1", "R1 1 2 1k", "R2 2 3 1k", "C1 1 3 100n", "C2 2 0 1u", "R3 3 0 10k"],
                              "1 0 3 0 vol zer"),
}  # fmt: skip


@pytest.mark.ngspice
@needs_ngspice
@pytest.mark.parametrize("name", PZ_DECKS)
def test_pz_poles_and_zeros_match_ngspice(name):
    cards, arguments = PZ_DECKS[name]
    run = ngspice.run_deck("pz deck", cards, [f"pz {arguments}"])
    assert run.failure is None, run.stderr
    [(_, vectors)] = run.plots
    reference = {kind: np.sort_complex(np.array([v[0] for k, v in vectors.items() if k.startswith(f"v({kind}(")]))
                 for kind in ("pole", "zero")}  # fmt: skip
    functions, _ = _quantities("deck\n" + "\n".join(cards) + f"\n.pz {arguments}\n")
    [h] = functions
    find = arguments.split()[-1]
    if find in ("pol", "pz"):
        np.testing.assert_allclose(np.sort_complex(h.poles), reference["pole"], rtol=1e-6)
    if find in ("zer", "pz"):
        np.testing.assert_allclose(np.sort_complex(h.zeros), reference["zero"], rtol=1e-6, atol=1e-9)
