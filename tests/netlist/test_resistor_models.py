"""ngspice's resistor model: ``.model NAME R (...)``, the semiconductor resistor (L=, W=) and model defaults.

Each resistance is written beside its card by ngspice 39's rule (netc.netlist.resistor_models):
R = RSH (L - 2 SHORT) / (W - 2 NARROW) when L W RSH > 0, else the model's R=; a value on the card
wins; the model's TC1/TC2/TCE apply where the card gives none, TCE given anywhere wins; the
model's TNOM is the nominal temperature. Every deck is this project's; ngspice 39 is run on it.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import netc
from tests.support import ngspice

needs_ngspice = pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")

T = 50.0  # the circuit's temperature (.temp), 23 degrees above the nominal 27
D = T - 27.0

#: card (after "Rk k 0"), model cards it uses, resistance by ngspice 39's rule
CARDS = {
    "model R=": ("ra", 1000.0 * 1.01 ** (0.5 * D)),
    "the card's tc1= loses to the model's tce": ("ra tc1=0.01", 1000.0 * 1.01 ** (0.5 * D)),
    "the card's tce= wins over the model's tc1": ("rb tce=0.5", 1000.0 * 1.01 ** (0.5 * D)),
    "a value with a model: the model's tc1": ("500 rb", 500.0 * (1 + 0.01 * D)),
    "the model after the value, either order": ("rb 500", 500.0 * (1 + 0.01 * D)),
    "geometry with SHORT and NARROW (DW) and the model's TNOM": ("rc l=20u w=5u", 100.0 * (20 - 4) / (5 - 2)),
    "the model's L and DEFW": ("rd", 100.0 * 8 / 4),
    "no RSH: the model's R=": ("re l=8u", 3e3),
    "m= and scale=": ("ra m=2 scale=3", 1000.0 * 1.01 ** (0.5 * D) * 3 / 2),
    "default length, model tc1 and tc2": ("rf w=3u", 10.0 * 10 / 3 * (1 + 0.01 * D + 0.001 * D**2)),
    "r= on the card": ("r=2k", 2e3),
    "a model in its own tnom, the card's temp=": ("rg l=20u w=5u tc1=0.01 temp=37", 400.0 * (1 + 0.01 * 20)),
}
MODELS = """.model ra r r=1000 tce=0.5
.model rb r r=1000 tc1=0.01
.model rc r rsh=100 short=2u dw=1u r=7 tnom=40
.model rd r rsh=100 defw=4u l=8u
.model re R (r=3k)
.model rf r rsh=10 tc1=0.01 tc2=0.001
.model rg r rsh=100 tnom=17
"""
DECK = f".temp {T:g}\n" + "".join(f"V{k} {k} 0 1\nR{k} {k} 0 {card}\n" for k, (card, _) in enumerate(CARDS.values(), 1))
DECK += MODELS


def parse(text: str, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", netc.NetcWarning)
        return netc.parse(text, **kwargs)


def test_resistances_follow_ngspices_rule():
    ckt = parse("models\n" + DECK)
    found = {name: ckt.element(f"R{k}").resistance for k, name in enumerate(CARDS, 1)}
    assert found == pytest.approx({name: r for name, (_, r) in CARDS.items()}, rel=1e-13)


@needs_ngspice
@pytest.mark.ngspice
def test_the_operating_point_agrees_with_ngspice():
    text = "models\n" + DECK
    signals = [f"i(V{k})" for k in range(1, len(CARDS) + 1)]
    theirs = ngspice.run_op(text, signals)
    ours = netc.operating_point(parse(text))
    assert {s: ours[s] for s in signals} == pytest.approx(theirs, rel=1e-12)
    assert [-1 / theirs[s] for s in signals] == pytest.approx([r for _, r in CARDS.values()], rel=1e-12)


# a geometry of zero effective width: infinite resistance in DC (open), the card's ac= in AC, as ngspice
OPEN = "open\nV1 1 0 DC 1 AC 1\nVR 1 2 0\nR1 2 0 rz l=11u w=2u ac=2.5k\nR2 1 0 1k\n.model rz r rsh=1000 narrow=1u\n"


def test_zero_effective_width_is_an_open_circuit_in_dc_and_the_ac_resistance_in_ac():
    ckt = netc.parse(OPEN, filename="open.cir")
    assert ckt.element("R1").resistance == np.inf and ckt.element("R1").ac_resistance == 2.5e3
    (found,) = [w for w in ckt.warnings if "effective width" in w.message]
    assert (found.span.line, found.span.column) == (4, 1)
    assert found.message.startswith("R1: the effective width W - 2 NARROW is 0: the resistance is infinite")
    assert netc.operating_point(ckt)["i(VR)"] == 0.0
    _, response = netc.ac(ckt, [1e3], outputs=["i(VR)"])
    assert response["i(VR)"][0] == pytest.approx(1 / 2.5e3, rel=1e-14)


@needs_ngspice
@pytest.mark.ngspice
def test_the_open_circuit_agrees_with_ngspice():
    ckt = parse(OPEN)
    assert netc.operating_point(ckt)["i(VR)"] == pytest.approx(ngspice.run_op(OPEN, ["i(VR)"])["i(VR)"], abs=1e-15)
    freqs, theirs = ngspice.run_ac(OPEN, ["i(VR)"], [1e3])
    _, ours = netc.ac(ckt, freqs, outputs=["i(VR)"])
    assert ours["i(VR)"] == pytest.approx(theirs["i(VR)"], rel=1e-12)


SWEPT = """temperature
V1 1 0 1
R1 1 0 1k tc1=2m tc2=30u
V2 2 0 1
R2 2 0 rt
V3 3 0 1
R3 3 0 2k rt tc1=5m
.model rt r r=1000 tc1=2m tc2=30u tce=700m
.dc TEMP 10 100 10
"""


def test_a_temperature_sweep_moves_every_resistance_by_its_coefficients():
    result = netc.dc_sweep(netc.deck(text=SWEPT), outputs=["i(V1)", "i(V2)", "i(V3)"])
    dt = result.values - 27.0
    assert -1 / result.outputs["i(V1)"] == pytest.approx(1e3 * (1 + 2e-3 * dt + 30e-6 * dt**2), rel=1e-13)
    assert -1 / result.outputs["i(V2)"] == pytest.approx(1e3 * 1.01 ** (0.7 * dt), rel=1e-13)
    assert -1 / result.outputs["i(V3)"] == pytest.approx(2e3 * 1.01 ** (0.7 * dt), rel=1e-13)  # the model's tce wins


@needs_ngspice
@pytest.mark.ngspice
def test_the_temperature_sweep_agrees_with_ngspice():
    signals = ["i(V1)", "i(V2)", "i(V3)"]
    values, theirs = ngspice.run_dc(SWEPT, signals, "temp", 10.0, 100.0, 10.0)
    result = netc.dc_sweep(netc.deck(text=SWEPT), outputs=signals)
    assert result.values == pytest.approx(values, rel=1e-12)
    for signal in signals:
        assert result.outputs[signal] == pytest.approx(theirs[signal], rel=1e-12), signal


def test_a_model_inside_a_subcircuit_is_evaluated_per_instance():
    text = "t\nV1 1 0 1\nX1 1 cell w=5u\nX2 1 cell w=3u\n.subckt cell a w=1u\nR1 a 0 rs l=10u w={w}\n"
    text += ".model rs r rsh={sheet}\n.param sheet=50\n.ends\n"
    ckt = parse(text)
    assert ckt.element("X1.R1").resistance == pytest.approx(50 * 10 / 5, rel=1e-14)
    assert ckt.element("X2.R1").resistance == pytest.approx(50 * 10 / 3, rel=1e-14)


def test_a_bare_name_is_a_parameter_when_no_model_has_it():
    ckt = parse("t\nV1 1 0 1\nR1 1 0 rval\n.param rval=3k\n")
    assert ckt.element("R1").resistance == 3e3


@pytest.mark.parametrize(
    "cards, line, column, message",
    [
        ("R1 1 0 rm\n.model rm r rsh=1 xyz=3\n", 4, 19, ".model rm: unknown resistor parameter XYZ is ignored (as ngspice does)"),
        ("R1 1 0 rm\n.model rm r r=1k dw=1u narrow=2u\n", 4, 24,
         ".model rm: resistor parameter NARROW is given twice (as DW and NARROW); the last one counts"),
        ("R1 1 0 rm\n.model rm r r=1k kf=1e-25\n", 4, 1,
         ".model rm: KF (the resistor's flicker noise) is not computed; the noise analysis has the thermal noise only"),
    ],
)  # fmt: skip
def test_model_parameters_netc_ignores_are_warned_where_they_are(cards, line, column, message):
    ckt = parse("t\nV1 1 0 1\n" + cards)
    assert [(w.span.line, w.span.column, w.message) for w in ckt.warnings] == [(line, column, message)]


@pytest.mark.parametrize(
    "cards, column, message",
    [
        ("R1 1 0 dm\n.model dm d is=1e-14\n", 1, "R1: 'dm' is a D model, not a resistor model (R)"),
        ("R1 1 0 1k nomodel\n", 1, "R1: no .model named 'nomodel'"),
        ("R1 1 0 l=1u\n", 12, "R1: expected a value after the two nodes"),
        ("R1 1 0 rm\n.model rm r tc1=1m\n", 1, "R1: no resistance: the card gives none, and its model neither R= nor"),
        ("R1 1 0 1k 2k\n", 11, "R1: unexpected '2k' after the value"),
    ],
)
def test_a_resistor_without_a_resistance_or_with_a_wrong_model_is_an_error_at_the_card(cards, column, message):
    with pytest.raises(netc.NetlistError) as caught:
        netc.parse("t\nV1 1 0 1\n" + cards)
    [diagnostic] = caught.value.errors
    assert (diagnostic.span.line, diagnostic.span.column) == (3, column)
    assert diagnostic.message.startswith(message)


def test_print_reads_comma_separated_signals_as_ngspice_does():
    ckt = netc.parse("t\nV1 1 0 1\nR1 1 2 1k\nR2 2 0 1k\n.print dc v(1), v(2) ,i(V1)\n")
    assert [str(s) for s in ckt.outputs] == ["v(1)", "v(2)", "i(V1)"]
