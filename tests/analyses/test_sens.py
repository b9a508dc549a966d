"""``.sens`` and ``netc sens``: DC and AC sensitivities against closed forms, finite differences and ngspice 39."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

import netc
from netc.cli import main
from tests.support import ngspice
from tests.support.circuits import generate

needs_ngspice = pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")

DECK = [
    "V1 1 0 dc 2 ac 1", "I1 0 3 dc 1m", "R1 1 2 1k", "R2 2 0 3k", "R3 2 3 2k", "C1 2 0 1u",
    "E1 4 0 2 0 2", "R4 4 0 1k", "G1 0 5 2 0 1m", "R5 5 0 1k", "H1 6 0 V1 100", "R6 6 0 1k",
]  # fmt: skip


def _circuit(extra: str = "") -> netc.Circuit:
    return netc.parse("sens\n" + "\n".join(DECK) + "\n" + extra)


def test_dc_sensitivities_of_a_divider_with_a_current_source_by_hand():
    result = netc.sensitivity(_circuit(".sens v(4)\n"))
    d = result.sensitivities
    # v(2) = (V1 + I1 R1) R2 / (R1 + R2) = 2.25 V and v(4) = 2 v(2)
    assert d["V1"] == pytest.approx(2 * 0.75, rel=1e-12)
    assert d["I1"] == pytest.approx(2 * 750, rel=1e-12)
    assert d["R1"] == pytest.approx(2 * 3e3 * (1e-3 * 3e3 - 2) / 4e3**2, rel=1e-12)
    assert d["E1"] == pytest.approx(2.25, rel=1e-12)
    assert d["R3"] == pytest.approx(0, abs=1e-15) and d["C1"] == 0 and d["G1"] == 0


def test_every_dc_sensitivity_equals_a_finite_difference_of_the_operating_point():
    circuit = _circuit()
    result = netc.sensitivity(circuit, "v(6)")
    for element in circuit.elements:
        step = 1e-6 * (element.value or 1.0)
        moved = []
        for sign in (1, -1):
            changed = dataclasses.replace(element, **{element.value_field: element.value + sign * step})
            elements = tuple(changed if e is element else e for e in circuit.elements)
            moved.append(netc.operating_point(dataclasses.replace(circuit, elements=elements))["v(6)"])
        finite = (moved[0] - moved[1]) / (2 * step)
        assert result.sensitivities[element.name] == pytest.approx(finite, rel=1e-6, abs=1e-9), element.name


def test_ac_sensitivities_equal_finite_differences_of_the_ac_response():
    circuit = _circuit()
    freqs = np.array([10.0, 300.0])
    result = netc.sensitivity(circuit, "v(4)", freqs=freqs)
    for element in circuit.elements:
        if element.kind in ("vsource", "isource"):
            continue
        step = 1e-6 * element.value
        moved = []
        for sign in (1, -1):
            changed = dataclasses.replace(element, **{element.value_field: element.value + sign * step})
            elements = tuple(changed if e is element else e for e in circuit.elements)
            moved.append(netc.ac(dataclasses.replace(circuit, elements=elements), freqs, outputs=["v(4)"])[1]["v(4)"])
        finite = (moved[0] - moved[1]) / (2 * step)
        np.testing.assert_allclose(result.sensitivities[element.name], finite, rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(result.sensitivities["V1.acmag"], netc.ac(circuit, freqs, outputs=["v(4)"])[1]["v(4)"])


def test_sens_card_with_ac_gives_the_sweep_and_netc_sens_writes_the_contract_json(tmp_path, capsys):
    path = tmp_path / "deck.cir"
    path.write_text("sens\n" + "\n".join(DECK) + "\n.sens v(4) ac dec 1 1 100\n")
    assert main(["sens", str(path), "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["freq"] == pytest.approx([1, 10, 100]) and len(data["sensitivities"]["C1"]) == 3
    assert main(["sens", str(path), "--output", "v(4)", "--ac", "dec 1 1 10", "--format", "json"]) == 0
    assert len(json.loads(capsys.readouterr().out)["freq"]) == 2
    path.write_text("sens\n" + "\n".join(DECK) + "\n.sens v(4)\n")
    assert main(["sens", str(path), "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["sensitivities"]["R1"] == pytest.approx(3.75e-4, rel=1e-12)
    assert main(["sens", str(path)]) == 0
    assert "DC sensitivities of v(4)" in capsys.readouterr().out


def test_a_sens_card_without_a_sweep_or_with_a_bad_one_is_refused_at_its_word():
    with pytest.raises(netc.NetlistError, match=r"<string>:14:12: error: \.sens: expected 'ac'"):
        _circuit(".sens v(4) tran 1 1 1 1\n")
    with pytest.raises(netc.CircuitError, match="needs an output"):
        netc.sensitivity(_circuit())


# -- against ngspice ---------------------------------------------------------------------


def _ngspice_name(name: str, circuit) -> str:
    """ngspice's .sens vector for a netc key: r1, v1, i1, c1, e1_gain ... and i1_acmag."""
    if name.endswith(".acmag"):
        return f"v({name[:-6].lower()}_acmag)"
    kind = circuit.element(name).kind
    return f"v({name.lower()}_gain)" if kind in ("vcvs", "vccs", "cccs", "ccvs") else f"v({name.lower()})"


SENS_DECKS = {"mixed sources": (DECK, "v(4)"), "current output": (DECK, "i(V1)")}
for _seed in (5, 23):
    _deck = generate(_seed, n_nodes=4, kinds=("R", "E", "F", "G", "H", "V", "I", "C", "L"))
    SENS_DECKS[f"random {_seed}"] = (_deck.text.splitlines()[1:-1], f"v({_deck.nodes[-1]})")


@pytest.mark.ngspice
@needs_ngspice
@pytest.mark.parametrize("name", SENS_DECKS)
def test_dc_sensitivities_match_ngspice(name):
    cards, output = SENS_DECKS[name]
    run = ngspice.run_deck("sens deck", cards, [f"sens {output}"])
    assert run.failure is None, run.stderr
    [(_, vectors)] = run.plots
    circuit = netc.parse("deck\n" + "\n".join(cards) + "\n")
    result = netc.sensitivity(circuit, output)
    compared = 0
    for key, value in result.sensitivities.items():
        reference = vectors.get(_ngspice_name(key, circuit))
        if reference is None:
            assert circuit.element(key).kind in ("capacitor", "inductor")  # ngspice's DC .sens leaves them out
            continue
        # ngspice perturbs each value by a relative 1e-6 (one-sided): its numbers carry that error
        assert value == pytest.approx(reference[0].real, rel=1e-4, abs=1e-9 * max(1.0, abs(reference[0]))), key
        compared += 1
    assert compared >= 5


@pytest.mark.ngspice
@needs_ngspice
def test_ac_sensitivities_match_ngspice_where_ngspice_is_consistent():
    run = ngspice.run_deck("sens deck", DECK, ["sens v(4) ac dec 1 1 100"])
    assert run.failure is None, run.stderr
    [(_, vectors)] = run.plots
    circuit = _circuit()
    result = netc.sensitivity(circuit, "v(4)", ac=("dec", 1, 1.0, 100.0))
    np.testing.assert_allclose(result.freq, vectors["frequency"].real, rtol=1e-12)
    # ngspice 39's AC .sens of a resistor is 0 past the first frequency (a quirk of its perturbation
    # loop, see docs/design.md); the capacitor, the gains and the AC magnitudes are compared everywhere
    for key in ("C1", "E1", "G1", "H1", "I1.acmag"):
        np.testing.assert_allclose(
            result.sensitivities[key], vectors[_ngspice_name(key, circuit)], rtol=1e-4, atol=1e-9
        )
    np.testing.assert_allclose(result.sensitivities["R1"][0], vectors["v(r1)"][0], rtol=1e-4)
