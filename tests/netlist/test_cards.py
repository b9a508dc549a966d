"""Each element card kind builds its typed element, with ngspice's values and defaults."""

import math

import pytest

import netc
from netc.netlist.elements import (
    CCCS,
    CCVS,
    VCCS,
    VCVS,
    Capacitor,
    CurrentSource,
    Inductor,
    MutualInductance,
    OpAmp,
    Resistor,
)  # fmt: skip
from netc.netlist.waveforms import Exponential, PiecewiseLinear, Pulse, Sine

from .ngspice_probe import device_values, needs_ngspice


def element(card, before="V9 90 0 1\nR9 90 0 1\nRa a 0 1\n"):
    ckt = netc.parse(f"t\n{before}{card}\n")
    return ckt.elements[-1] if not card.startswith("K") else ckt.element(card.split()[0])


def test_resistor():
    assert element("R1 a 0 2.2k") == Resistor("R1", "a", "0", 2200.0)


def test_capacitor_with_initial_voltage():
    assert element("C1 a 0 10n IC=1.5") == Capacitor("C1", "a", "0", 1e-8, ic=1.5)


def test_capacitor_without_ic_has_none():
    assert element("C1 a 0 10n").ic is None


def test_inductor_with_initial_current():
    assert element("L1 a 0 1m ic=-2m") == Inductor("L1", "a", "0", 1e-3, ic=-2e-3)


def test_mutual_inductance_names_its_inductors():
    found = element("K1 L1 l2 0.5", before="V1 1 0 1\nL1 1 0 1m\nL2 2 0 1m\nR2 2 0 1\n")
    assert found == MutualInductance("K1", "L1", "L2", 0.5)  # in the inductors' own spelling


def test_vcvs_vccs_cccs_ccvs():
    assert element("E1 a 0 90 0 10") == VCVS("E1", "a", "0", "90", "0", 10.0)
    assert element("G1 a 0 90 0 2m") == VCCS("G1", "a", "0", "90", "0", 2e-3)
    assert element("F1 a 0 v9 3") == CCCS("F1", "a", "0", "V9", 3.0)
    assert element("H1 a 0 V9 -500") == CCVS("H1", "a", "0", "V9", -500.0)


def test_ideal_opamp_and_finite_gain_opamp():
    assert element("E1 out 0 opamp 90 out") == OpAmp("E1", "out", "0", "90", "out")
    assert element("E1 out 0 OPAMP 90 out 1e5") == OpAmp("E1", "out", "0", "90", "out", 1e5)


def test_node_called_like_a_keyword_is_still_a_node():
    assert element("E1 a 0 opamp2 0 4", before="V1 opamp2 0 1\n").nodes == ("a", "0", "opamp2", "0")
    assert element("R1 dc ac 1", before="V1 dc 0 1\nR2 ac 0 1\n").nodes == ("dc", "ac")


@pytest.mark.parametrize(
    "card, dc, ac, phase",
    [
        ("V1 1 0 5", 5.0, 0.0, 0.0),
        ("V1 1 0 DC 5", 5.0, 0.0, 0.0),
        ("V1 1 0 dc=5", 5.0, 0.0, 0.0),
        ("V1 1 0 AC 1", 0.0, 1.0, 0.0),
        ("V1 1 0 ac", 0.0, 1.0, 0.0),  # ngspice: AC with no magnitude is 1 (ac lin 1 1 1; print v(11))
        ("V1 1 0 dc 3 ac 1 45", 3.0, 1.0, 45.0),
        ("V1 1 0 ac 1 dc 2", 2.0, 1.0, 0.0),
        ("V1 1 0 4 ac 2", 4.0, 2.0, 0.0),
    ],
)
def test_voltage_source_dc_and_ac_in_any_order(card, dc, ac, phase):
    found = element(card)
    assert (found.dc, found.ac_magnitude, found.ac_phase) == (dc, ac, phase)


# Recorded with ngspice 39, `op` then `print v(k)`: with no DC value, the operating
# point uses the waveform's value at t = 0 ("dc value used for op instead of transient
# time=0 value" otherwise).
NGSPICE_OP_VALUES = [
    ("PULSE(2 5 1u 1n 1n 1u 2u)", 2.0),
    ("SIN(0.5 1 1k)", 0.5),
    ("SIN 0.5 1 1k 0 0 90", 1.5),
    ("SIN(0.5 1 1k 1m 10 30)", 1.0),
    ("dc 3 ac 1 45 sin(0 1 1k)", 3.0),
    ("pwl(0 1.5 1m 2)", 1.5),
    ("PWL(1m 3 2m 4)", 3.0),
    ("exp(0.25 1 1u 1u)", 0.25),
    ("sin(0,1,1k) dc 7", 7.0),
    ("4 ac 1 sin(0 1 1k)", 4.0),
    ("PULSE 1 2", 1.0),
    ("PULSE(-1 2 1u) dc=3", 3.0),
    ("PWL 0 1, 1m 2", 1.0),
]


@pytest.mark.parametrize("spec, op", NGSPICE_OP_VALUES)
def test_source_dc_is_the_value_ngspice_uses_at_the_operating_point(spec, op):
    assert element(f"V1 1 0 {spec}").dc == pytest.approx(op)


@needs_ngspice
@pytest.mark.ngspice
def test_source_operating_points_agree_with_ngspice():
    cards = "\n".join(f"V{k} n{k} 0 {spec}\nR{k} n{k} 0 1" for k, (spec, _) in enumerate(NGSPICE_OP_VALUES))
    found = device_values(cards, [f"v(n{k})" for k in range(len(NGSPICE_OP_VALUES))])
    ours = netc.parse("sources\n" + cards)
    for k, (spec, _) in enumerate(NGSPICE_OP_VALUES):
        assert ours.element(f"V{k}").dc == pytest.approx(found[f"v(n{k})"], abs=1e-9), spec


def test_waveforms_keep_omitted_parameters_as_none():
    assert element("V1 1 0 PULSE(0 1 1u)").waveform == Pulse(0.0, 1.0, 1e-6)
    assert element("V1 1 0 sin 0 1 1k").waveform == Sine(0.0, 1.0, 1000.0)
    assert element("V1 1 0 EXP(0 1 1u 2u 3u 4u)").waveform == Exponential(0.0, 1.0, 1e-6, 2e-6, 3e-6, 4e-6)


def test_pwl_pairs_repeat_and_delay():
    wave = element("V1 1 0 pwl(0 1 1m 2 r=0 td=1m)").waveform
    assert wave == PiecewiseLinear((0.0, 1e-3), (1.0, 2.0), repeat=0.0, delay=1e-3)


def test_pwl_times_must_not_decrease():
    with pytest.raises(netc.NetlistError) as caught:
        element("V1 1 0 pwl(0 1 2m 2 1m 3)")
    assert "must not decrease" in caught.value.errors[0].message


def test_current_source_pushes_from_its_first_node():
    found = element("I1 0 a 1m AC 1")
    assert isinstance(found, CurrentSource) and (found.n_pos, found.n_neg, found.dc, found.ac_magnitude) == (
        "0",
        "a",
        1e-3,
        1.0,
    )


def test_waveform_parameters_may_be_expressions():
    ckt = netc.parse("t\n.param amp=2\nV1 1 0 SIN(0 {amp} {1k*2})\nR1 1 0 1\n")
    assert ckt.element("V1").waveform == Sine(0.0, 2.0, 2000.0)


def test_value_given_twice_warns_and_the_last_counts():
    ckt = netc.parse("t\nV1 1 0 dc 1 dc 2\nR1 1 0 1\n")
    assert ckt.element("V1").dc == 2.0
    assert "given twice" in ckt.warnings[0].message


def test_bare_parameter_name_is_a_value_as_in_ngspice():
    # ngspice 39 substitutes `R3 3 0 a` with .param a = 1k*2: resistance 2000 (show r)
    assert netc.parse("t\n.param a = 1k*2\nV1 1 0 1\nR3 1 0 a\n").element("R3").resistance == 2000.0


def test_element_names_keep_their_spelling_and_nodes_take_the_first():
    ckt = netc.parse("t\nVin IN 0 1\nrLoad in Out 1k\nC1 OUT gnd 1u\n")
    assert [e.name for e in ckt.elements] == ["Vin", "rLoad", "C1"]
    assert ckt.nodes == ("IN", "Out")
    assert ckt.element("rload").nodes == ("IN", "Out") and ckt.element("C1").nodes == ("Out", "0")


def test_gnd_is_ground():
    assert netc.parse("t\nV1 1 GND 1\nR1 1 gnd 1k\n").nodes == ("1",)


def test_duplicate_names_are_an_error_at_the_second_card_in_any_case():
    with pytest.raises(netc.NetlistError) as caught:
        netc.parse("t\nV1 1 0 1\nR1 1 0 1k\nr1 1 0 2k\n")
    [diagnostic] = caught.value.errors
    assert (diagnostic.span.line, diagnostic.span.column) == (4, 1) and diagnostic.message.startswith("r1:")


def test_all_elements_have_spans_at_their_cards():
    ckt = netc.parse("t\nV1 1 0 1\n  R1 1 2 1k\nC1 2 0\n+ 1u\n")
    assert [(e.span.line, e.span.column) for e in ckt.elements] == [(2, 1), (3, 3), (4, 1)]


def test_values_are_floats_in_si():
    for e in netc.parse("t\nV1 1 0 1\nR1 1 2 1k\nC1 2 0 1u\nL1 2 0 1m\n").elements:
        assert isinstance(e.value, float) and math.isfinite(e.value)
