"""SPICE numbers read as ngspice 39 reads them, and the trap warnings with their positions."""

import math

import pytest

import netc
from netc.netlist.values import read_expression_number, read_number

from .ngspice_probe import device_values, needs_ngspice

# Recorded with ngspice 39: a deck of "Rk k 0 TEXT" cards and
#   .control / op / show r : resistance / .endc
# run as `ngspice -b values.cir` (the same values come from
# test_card_values_agree_with_ngspice below when ngspice is installed).
NGSPICE_CARD_VALUES = [
    ("4k7", 4000.0),
    ("1d3", 1000.0),
    ("1meg", 1e6),
    ("2MEGA", 2e6),
    ("1MEGohm", 1e6),
    ("1mil", 2.54e-5),
    ("3Mil", 7.62e-5),
    ("10M", 0.01),
    ("1kOhm", 1000.0),
    ("1megohm", 1e6),
    (".5", 0.5),
    ("5.", 5.0),
    ("+2", 2.0),
    ("-1e-3", -1e-3),
    ("1e3k", 1e6),
    ("1x", 1.0),
    ("1a", 1.0),
    ("1f", 1e-15),
    ("1t", 1e12),
    ("1g", 1e9),
    ("1.5e-3u", 1.5e-9),
    ("1e", 1.0),
    ("1.2.3", 1.2),
    ("10uF", 1e-5),
    ("1D3", 1e3),
    ("1E+3", 1e3),
    ("1.e2", 100.0),
    ("1e3.5", 1000.0),
    ("5k_3", 5000.0),
    ("1meg5", 1e6),
    ("1\u00b5", 1e-6),
    ("1\u03bc", 1.0),
    ("1k\u03a9", 1000.0),
    ("1k\u2126", 1000.0),
]


@pytest.mark.parametrize("text, value", NGSPICE_CARD_VALUES)
def test_card_value_is_what_ngspice_reads(text, value):
    assert read_number(text).value == pytest.approx(value, rel=1e-12)


@pytest.mark.parametrize("text", ["1k-2", "1-2", "1k+2", "1D-3", "1d+3", "9k*x", "1k/2", "abc", "", "k1", "e3"])
def test_words_ngspice_splits_or_cannot_read_are_not_numbers(text):
    # ngspice reads "1k-2" as two numbers, giving the resistor -2 ("1D-3": -3, "1d+3": 3;
    # `print @r1[resistance]` after `op`): netc refuses the word instead
    assert read_number(text) is None


def test_scale_factors_are_case_insensitive_and_m_is_milli():
    assert [read_number(t).value for t in ("1K", "1k", "1MEG", "1Meg", "1M", "1m", "1U", "1N", "1P")] == pytest.approx(
        [1e3, 1e3, 1e6, 1e6, 1e-3, 1e-3, 1e-6, 1e-9, 1e-12]
    )


@needs_ngspice
@pytest.mark.ngspice
def test_card_values_agree_with_ngspice():
    texts = [t for t, _ in NGSPICE_CARD_VALUES]
    cards = "\n".join(f"R{k} n{k} 0 {t}" for k, t in enumerate(texts)) + "\nV1 n0 0 1"
    found = device_values(cards, [f"@r{k}[resistance]" for k in range(len(texts))])
    ours = netc.parse("values\n" + cards)
    for k, text in enumerate(texts):
        assert ours.element(f"R{k}").resistance == pytest.approx(found[f"@r{k}[resistance]"], rel=1e-6), text


# Recorded with ngspice 39 (numparam): "Rk k 0 {EXPR}" cards, `show r : resistance`.
NGSPICE_EXPRESSION_NUMBERS = [
    ("1a", 1.0),
    ("10mil", 0.01),  # numparam has no MIL: m (milli), then ignored letters
    ("2.5meg", 2.5e6),
    ("3MEG", 3e6),
    ("1e3", 1e3),
    ("1e3k", 1e6),
    ("10uF", 1e-5),
    ("1kohm", 1e3),
    ("1.5e-3u", 1.5e-9),
]


@pytest.mark.parametrize("text, value", NGSPICE_EXPRESSION_NUMBERS)
def test_number_inside_an_expression_is_what_numparam_reads(text, value):
    assert read_expression_number(text).value == pytest.approx(value, rel=1e-12)


@pytest.mark.parametrize("text", ["4k7", "1d3"])
def test_digits_after_letters_are_refused_inside_expressions_as_ngspice_does(text):
    # ngspice: "Misplaced operator" for {4k7}, {1d3} and .param p=4k7
    assert isinstance(read_expression_number(text), str)


def _warnings(text):
    return [(d.span.line, d.span.column, d.message, d.hint) for d in netc.parse(text).warnings]


def test_f_on_a_capacitor_is_femto_and_warned_at_the_value():
    ckt = netc.parse("t\nV1 1 0 1\nR1 1 2 1k\nC1 2 0 1F\n")
    assert ckt.element("C1").capacitance == 1e-15
    [(line, column, message, hint)] = _warnings("t\nV1 1 0 1\nR1 1 2 1k\nC1 2 0 1F\n")
    assert (line, column) == (4, 8)
    assert "C1" in message and "femto" in message


def test_farad_unit_after_a_scale_factor_is_not_a_trap():
    assert _warnings("t\nV1 1 0 1\nR1 1 2 1k\nC1 2 0 10uF\n") == []


def test_a_current_source_in_amperes_is_not_atto_in_ngspice():
    # ngspice 39 has no atto: `I1 3 0 1a` gives dc = 1 (show i : dc)
    ckt = netc.parse("t\nI1 0 1 1A\nR1 1 0 1k\n")
    assert ckt.element("I1").dc == 1.0
    assert ckt.warnings == ()


def test_m_on_a_resistor_is_milli_and_asks_about_meg():
    text = "t\nV1 1 0 1\nR1 1 0 10M\n"
    assert netc.parse(text).element("R1").resistance == pytest.approx(0.01)
    [(line, column, message, hint)] = _warnings(text)
    assert (line, column) == (3, 8)
    assert "R1" in message and "milli" in message and "MEG" in hint


def test_m_below_one_on_a_resistor_is_not_warned():
    assert _warnings("t\nV1 1 0 1\nR1 1 0 0.5m\n") == []


def test_digits_after_a_scale_factor_read_as_ngspice_and_warn():
    text = "t\nV1 1 0 1\nR1 1 0 4k7\n"
    assert netc.parse(text).element("R1").resistance == 4000.0
    [(line, column, message, hint)] = _warnings(text)
    assert (line, column) == (3, 8)
    assert "4000" in message and hint == "write 4.7k"


def test_an_inductor_unit_on_a_capacitor_is_warned():
    [(line, column, message, _)] = _warnings("t\nV1 1 0 1\nR1 1 2 1\nC1 2 0 10uH\n")
    assert (line, column) == (4, 8) and "does not fit a capacitance" in message


def test_a_farad_unit_on_an_inductor_is_warned():
    text = "t\nV1 1 0 1\nR1 1 2 1\nL1 2 0 1uF\n"
    assert netc.parse(text).element("L1").inductance == 1e-6
    [(_, _, message, _)] = _warnings(text)
    assert "L1" in message and "does not fit an inductance" in message


def test_micro_sign_reads_as_micro_with_a_warning():
    text = "t\nV1 1 0 1\nR1 1 2 1\nC1 2 0 1\u00b5F\n"
    assert netc.parse(text).element("C1").capacitance == pytest.approx(1e-6)
    [(line, column, message, _)] = _warnings(text)
    assert (line, column) == (4, 8) and "micro" in message


def test_greek_mu_is_ignored_like_ngspice_and_warned():
    text = "t\nV1 1 0 1\nR1 1 2 1\nC1 2 0 1\u03bcF\n"
    assert netc.parse(text).element("C1").capacitance == 1.0
    assert "Greek letter mu" in _warnings(text)[0][2]


def test_ohm_sign_is_accepted_with_a_warning():
    text = "t\nV1 1 0 1\nR1 1 0 2.2k\u03a9\n"
    assert netc.parse(text).element("R1").resistance == pytest.approx(2200.0)
    [(_, _, message, _)] = _warnings(text)
    assert "ohm sign" in message


def test_trap_in_a_continuation_is_positioned_on_its_own_line():
    text = "t\nV1 1 0 1\nR1 1 0\n+   4k7\n"
    [(line, column, _, _)] = _warnings(text)
    assert (line, column) == (4, 5)


def test_a_value_too_large_for_a_float_is_an_error():
    with pytest.raises(netc.NetlistError) as caught:
        netc.parse("t\nV1 1 0 1\nR1 1 0 1e999\n")
    [diagnostic] = caught.value.errors
    assert (diagnostic.span.line, diagnostic.span.column) == (
        3,
        8,
    ) and "too large: double precision ends at 1.8e308" in diagnostic.message


def test_a_signed_word_is_an_error_at_the_value():
    with pytest.raises(netc.NetlistError) as caught:
        netc.parse("t\nV1 1 0 1\nR1 1 0 1k-2\n")
    [diagnostic] = caught.value.errors
    assert (diagnostic.span.line, diagnostic.span.column) == (3, 8)
    assert diagnostic.message.startswith("R1: cannot read '1k-2'")


def test_values_are_finite_floats():
    for text, _ in NGSPICE_CARD_VALUES:
        assert math.isfinite(read_number(text).value)


def test_lengths_in_meters_read_as_ngspice_without_a_warning():
    text = "t\nV1 a 0 5\nR1 a b 1k\nM1 b a 0 0 NMQ W=10um L=1u\n.model NMQ NMOS(VTO=0.7 KP=1e-4)\n"
    element = netc.parse(text).element("M1")
    assert (element.width, element.length) == (pytest.approx(1e-5), pytest.approx(1e-6))
    assert _warnings(text) == []


def test_every_quantity_a_card_names_has_its_unit_words():
    from netc.netlist.kinds import KINDS
    from netc.netlist.values import value_warnings

    quantities = {value.quantity for kind in KINDS for value in (*kind.fields, *kind.params)} - {None}
    for quantity in quantities:
        assert value_warnings(read_number("1x"), "1x", quantity), quantity
