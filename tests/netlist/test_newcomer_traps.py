"""What a newcomer hit in the netlist: only real traps warn, and each error says the fix.

Each case replays a report (issue 21) with the old failure beside it: an
ordinary title warned as a card, a lowercase milli asked about MEG, a space
between a value and its unit read as a parameter name, and IC= on a
capacitor silently ignored by a ``.tran`` without ``uic``.
"""

from __future__ import annotations

import contextlib
import warnings

import numpy as np
import pytest

import netc
from netc.netlist.diagnostics import NetlistError
from tests.support import ngspice

BODY = "V1 in 0 AC 1\nR1 in out 1k\nC1 out 0 1u\n"
needs_ngspice = pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")


def _warnings(text):
    return [(d.span.line, d.span.column, d.message, d.hint) for d in netc.parse(text).warnings]


# ============================================================================ the title line


@pytest.mark.parametrize(
    "title",
    [
        "Lab 3 question 2",  # reads as the inductor Lab from 3 to question, 2 H: was warned
        "RC filter 1k 1u",  # reads as the resistor RC from filter to 1k, 1u ohm: was warned
        "Critically damped RLC",
        "Exercise 4.2: RC low-pass",
    ],
)
def test_an_ordinary_title_is_not_taken_for_a_card(title):
    assert _warnings(f"{title}\n{BODY}") == []


@pytest.mark.parametrize("first", ["R1 in out 1k", "V1 in 0 AC 1", "C2 out 0 1u", ".tran 1u 1m"])
def test_a_card_on_the_first_line_is_warned(first):
    [(line, column, message, hint)] = _warnings(f"{first}\nV2 x 0 1\nR9 x 0 1k\n")
    assert (line, column) == (1, 1)
    assert "the first line is the title" in message and "add a title line" in hint


# ============================================================================ M is milli


@pytest.mark.parametrize(("value", "ohms"), [("10m", 0.01), ("10mOhm", 0.01), ("470m", 0.47), ("2.2mohm", 0.0022)])
def test_a_lowercase_milli_on_a_resistor_is_not_asked_about_meg(value, ohms):
    ckt = netc.parse(f"t\nV1 1 0 1\nR1 1 0 {value}\n")
    assert ckt.element("R1").resistance == pytest.approx(ohms, rel=1e-15)
    assert _warnings(f"t\nV1 1 0 1\nR1 1 0 {value}\n") == []


@pytest.mark.parametrize(("value", "meant"), [("10M", "10MEG"), ("10Mohm", "10MEGohm"), ("2.2MOhm", "2.2MEGOhm")])
def test_a_capital_m_on_a_resistor_asks_about_meg(value, meant):
    [(line, column, message, hint)] = _warnings(f"t\nV1 1 0 1\nR1 1 0 {value}\n")
    assert (line, column) == (3, 8)
    assert "milli" in message and hint == f"did you mean MEG? write {meant}"


def test_a_capital_m_before_hz_asks_about_meg_and_a_lowercase_one_does_not():
    deck = "t\nV1 1 0 SIN(0 1 {f})\nR1 1 0 1k\n"
    assert any("MEG" in (h or "") for *_, h in _warnings(deck.format(f="5MHz")))
    assert not any("MEG" in (h or "") for *_, h in _warnings(deck.format(f="5mHz")))


# ============================================================================ a space before the unit


@pytest.mark.parametrize(
    ("card", "column", "written", "joined"),
    [
        ("C2 out 0 10 uF", 12, "10 uF", "10uF"),  # was "expected '=' after 'uF'"
        ("R2 out 0 4.7 k", 13, "4.7 k", "4.7k"),
        ("R2 out 0 10  ohm", 12, "10  ohm", "10ohm"),
    ],
)
def test_a_space_between_a_value_and_its_unit_says_to_remove_it(card, column, written, joined):
    with pytest.raises(NetlistError) as raised:
        netc.parse(f"t\n{BODY}{card}\n")
    [d] = raised.value.diagnostics
    assert (d.span.line, d.span.column) == (5, column)  # at the space
    assert d.message == f"{card.split()[0]}: {written!r} has a space between the value and its unit"
    assert d.hint == f"remove the space: write {joined}"


def test_a_word_that_is_no_unit_after_the_value_keeps_the_parameter_message():
    with pytest.raises(NetlistError) as raised:
        netc.parse(f"t\n{BODY}C2 out 0 10 foo\n")
    assert raised.value.diagnostics[0].message == "C2: expected '=' after 'foo'"


# ============================================================================ IC= without uic

RC_IC = "discharge\nR1 a 0 1k\nC1 a 0 1u IC=5\n{tran}\n"


def test_ic_on_a_capacitor_with_a_tran_without_uic_warns_at_the_capacitor():
    [(line, column, message, hint)] = _warnings(RC_IC.format(tran=".tran 0.1m 1m"))
    assert (line, column) == (3, 1)
    assert message.startswith("C1: IC=5 is ignored: the .tran (line 4) has no uic")
    assert "DC operating point" in message and "uic" in hint


def test_ic_on_an_inductor_without_uic_warns_and_with_uic_does_not():
    deck = "t\nR1 a 0 1k\nL1 a 0 1m IC=2m\n{tran}\n"
    [(_, _, message, _)] = _warnings(deck.format(tran=".tran 1u 10u"))
    assert message.startswith("L1: IC=0.002 is ignored") and "initial current" in message
    assert _warnings(deck.format(tran=".tran 1u 10u uic")) == []
    assert _warnings(RC_IC.format(tran=".tran 0.1m 1m uic")) == []
    assert _warnings(RC_IC.format(tran=".ac dec 2 1 10")) == []  # no .tran: nothing is ignored


@needs_ngspice
def test_ngspice_ignores_ic_without_uic_as_the_warning_says():
    """The claim the warning makes: ngspice 39 starts at 0 V without uic, at IC= with it (closed form 5 e^{-t/RC})."""
    for tran, start in ((".tran 0.1m 1m", 0.0), (".tran 0.1m 1m uic", 5.0)):
        deck = RC_IC.format(tran=tran)
        times, values = ngspice.run_tran(deck, ["v(a)"], 1e-4, 1e-3, uic="uic" in tran)
        expected = start * np.exp(-times / 1e-3)
        np.testing.assert_allclose(values["v(a)"], expected, atol=1e-3 * max(start, 1.0))
        with pytest.warns(netc.NetcWarning) if "uic" not in tran else _quiet():
            ours_t, ours = netc.transient(netc.parse(deck), outputs=["v(a)"])
        np.testing.assert_allclose(ours["v(a)"], start * np.exp(-ours_t / 1e-3), atol=1e-3 * max(start, 1.0))


@contextlib.contextmanager
def _quiet():
    with warnings.catch_warnings():
        warnings.simplefilter("error", netc.NetcWarning)
        yield
