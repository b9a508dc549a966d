"""The block reading of plain cards (`netc.netlist.bulk`) gives what the per-card path gives, card for card."""

from __future__ import annotations

from contextlib import contextmanager

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import netc
from netc.netlist import bulk
from netc.netlist.bulk import PlainBlock
from netc.netlist.diagnostics import NetlistError
from netc.netlist.preprocess import split_cards


@contextmanager
def _blocks_from(lines: int):
    """Blocks for files of at least ``lines`` lines while the ``with`` block runs."""
    saved = bulk.MIN_LINES
    bulk.MIN_LINES = lines
    try:
        yield
    finally:
        bulk.MIN_LINES = saved


def _outcome(text: str):
    """Everything the reading of ``text`` decides: the circuit with every position, or every error."""
    try:
        circuit = netc.parse(text, "deck.cir")
    except NetlistError as exc:
        return "errors", [_said(d) for d in exc.diagnostics]
    spans = [element.span for element in circuit.elements]
    return circuit, circuit.nodes, spans, [_said(d) for d in circuit.diagnostics]


def _said(diagnostic) -> str:
    """``FILE:LINE:COL: severity: message (hint)``."""
    return f"{diagnostic.span}: {diagnostic.severity}: {diagnostic.message} ({diagnostic.hint})"


def _both(text: str):
    """(per-card outcome, block outcome) of ``text``."""
    with _blocks_from(10**9):
        per_card = _outcome(text)
    with _blocks_from(0):
        blocks = _outcome(text)
    return per_card, blocks


_MANTISSAS = ["1", "4.7", ".5", "5.", "+2", "-3", "0", "10", "2.25", "1e3", "1.5E-3", "2e+2", "7e-400", "1e400"]
_SCALES = ["", "", "t", "g", "meg", "MEG", "Meg", "k", "K", "m", "M", "u", "U", "n", "p", "P", "f", "F", "mil", "a"]
_UNITS = ["", "", "", "", "", "", "", "", "ohm", "F", "H", "V", "A", "x7"]
_odd_values = st.builds(lambda m, s, u: m + s + u, st.sampled_from(_MANTISSAS), st.sampled_from(_SCALES),
                        st.sampled_from(_UNITS)) | st.sampled_from(["{rv}", "xyz", "1k-2", "1d3", "1..2", "opamp"])  # fmt: skip
_clean_values = st.builds(lambda m, s: m + s, st.sampled_from(_MANTISSAS[:-2]), st.sampled_from(_SCALES[:-2]))
_values = st.one_of(_clean_values, _clean_values, _clean_values, _odd_values)
_nodes = st.sampled_from(["0", "gnd", "GND", "a", "A", "b", "n1", "N1", "n_2", "x.y", "in#"] * 3 + ["opamp", "params:"])
_letters = st.sampled_from(list("RrCcLlVvIi") * 3 + ["K", "E", "X", "Q"])
_names = st.builds(lambda letter, tail: letter + tail, _letters, st.sampled_from(["1", "2", "a", "A", "10", "_x", ""]))
_indent = st.sampled_from(["", "", "", "", "", " ", "   ", "\t"])
_gap = st.sampled_from([" ", "  ", "\t", " \t "])


@st.composite
def _card(draw) -> str:
    """A line of a flat deck: mostly plain cards, with every way a line can stop being one."""
    kind = draw(st.integers(0, 29))
    if kind == 0:
        return draw(st.sampled_from(["* a comment", "", "   ", "*R1 a b 1k", ".param rv=2k", ".op", ".ac dec 10 1 1meg",
                                     ".options temp=30", ".control", ".endc", ".end", ".tran 1u 1m"]))  # fmt: skip
    if kind == 1:
        return "+ " + draw(st.sampled_from(["1k", "tc1=0.1", "", "ac 1", "x"]))
    words = [draw(_names), draw(_nodes), draw(_nodes), draw(_values)]
    if kind == 2:
        words = words[: draw(st.integers(1, 3))] + [draw(_values)] * draw(st.integers(0, 2))
    gap = draw(_gap) if kind == 3 else " " * draw(st.integers(1, 2))
    line = draw(_indent) + gap.join(words)
    if kind == 4:
        line += draw(st.sampled_from([" ; comment", " $ note", "$x", " // c", "   ", "=1"]))
    return line


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(_card(), min_size=1, max_size=40))
def test_blocks_and_cards_read_a_random_flat_deck_alike(lines):
    text = "\n".join(["random deck", *lines, ""])
    per_card, blocks = _both(text)
    assert per_card == blocks


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(_names, _nodes, _nodes, _values), min_size=1, max_size=30))
def test_plain_decks_read_alike_with_crlf_and_a_bom(cards):
    text = "\ufefft\r\n" + "\r\n".join(" ".join(card) for card in cards) + "\r\nR0 a 0 1k\r\n"
    per_card, blocks = _both(text)
    assert per_card == blocks


def _ladder(sections: int, *, bad: str | None = None, at: int = 0) -> str:
    cards = ["V1 n0 0 1"]
    for k in range(sections):
        cards += [f"R{k} n{k} n{k + 1} 1k", f"C{k} n{k + 1} 0 1n"]
    if bad is not None:
        cards[at] = bad
    return "\n".join(["ladder", *cards, ".op", ""])


def test_a_big_deck_is_read_in_blocks():
    text = _ladder(1500)
    _, cards = split_cards(text.replace("\r\n", "\n"), "deck.cir", [], blocks=True)
    assert [type(card) for card in cards].count(PlainBlock) == 1  # V1's value 1 is plain too: one run
    assert sum(len(card) for card in cards if type(card) is PlainBlock) == 3001
    circuit = netc.parse(text, "deck.cir")
    assert (
        circuit.element("R1499").n_neg == "n1500" and circuit.element("C7").span.line == 18
    )  # title, V1, then R_k, C_k on lines 3 + 2k, 4 + 2k


def test_blocks_give_way_to_cards_where_a_deck_has_structure():
    text = _ladder(1500).replace(".op", ".subckt empty a\nR1 a 0 1\n.ends\n.op")
    _, cards = split_cards(text, "deck.cir", [], blocks=True)
    assert PlainBlock not in map(type, cards)


def test_a_bad_card_among_blocks_is_positioned_as_the_per_card_path_positions_it():
    # (both at their default: the deck is long enough for blocks)
    for bad in ("R77 n38 n39", "R77 n38 n39 1k 2k", "R77 n38 n39 1q(", "  C77 n38 0 {x}", "R77 n38 n39 1k\n+ tc1="):
        text = _ladder(1200, bad=bad, at=77)
        per_card, blocks = _both(text)
        assert per_card == blocks and per_card[0] == "errors"
        assert any(":79:" in message or ":80:" in message for message in per_card[1])  # card 77: line 79 (+ 80)


def test_values_read_in_blocks_warn_as_on_cards():
    text = _ladder(1200, bad="R2 n2 n3 2M", at=5).replace("C9 n10 0 1n", "C9 n10 0 3f")
    per_card, blocks = _both(text)
    assert per_card == blocks
    assert any("R2" in message and "milli" in message for message in blocks[3])
    assert any("C9" in message and "femto" in message for message in blocks[3])
    circuit = netc.parse(text)
    assert circuit.element("R2").resistance == 2e-3 and circuit.element("C9").capacitance == 3e-15


def test_the_element_limit_counts_the_cards_of_blocks():
    text = _ladder(1200)
    with _blocks_from(0):
        try:
            netc.parse(text, "deck.cir", limits=netc.Limits(max_elements=2000))
        except netc.LimitError as exc:
            blocked = [_said(d) for d in exc.diagnostics]
    with _blocks_from(10**9):
        try:
            netc.parse(text, "deck.cir", limits=netc.Limits(max_elements=2000))
        except netc.LimitError as exc:
            per_card = [_said(d) for d in exc.diagnostics]
    assert blocked == per_card and "deck.cir:2002:1" in per_card[-1]  # element 2001 (0-based 2000), on line 2002
