"""A circuit whose plain cards stay columns (`netc.netlist.element_store`) is the circuit the per-card path reads.

Compared: the elements (every field and position), the nodes in order, and
every diagnostic's text in order: the duplicate names, negative values,
IC= warnings, dangling nodes, shorted elements and source loops that the
checks after flattening find from the columns, with no element made.
"""

from __future__ import annotations

import dataclasses
import pickle
import threading
from contextlib import contextmanager

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import netc
from netc.netlist import bulk, topology
from netc.netlist.branch_columns import branch_columns
from netc.netlist.circuit import stored_elements
from netc.netlist.diagnostics import NetlistError, Span
from netc.netlist.element_store import Elements
from netc.netlist.elements import Resistor
from netc.netlist.frontend import parse


@contextmanager
def _reading(*, blocks: bool):
    """Blocks and the numpy topology check for every deck (``blocks``), or neither: the per-card, per-item path."""
    saved = bulk.MIN_LINES, topology._COLUMNS_FROM
    bulk.MIN_LINES, topology._COLUMNS_FROM = (0, 0) if blocks else (10**9, 10**9)
    try:
        yield
    finally:
        bulk.MIN_LINES, topology._COLUMNS_FROM = saved


def _said(diagnostic) -> str:
    return f"{diagnostic.span}: {diagnostic.severity}: {diagnostic.message} ({diagnostic.hint})"


def _outcome(text: str, *, blocks: bool):
    """Everything a reading of ``text`` decides, the circuit's elements made only after its checks ran."""
    with _reading(blocks=blocks):
        try:
            circuit = parse(text, "deck.cir")
        except NetlistError as exc:
            return "errors", [_said(d) for d in exc.diagnostics]
    said = [_said(d) for d in circuit.diagnostics]
    fields = [(type(e), dataclasses.astuple(e), e.span) for e in circuit.elements]
    return said, circuit.nodes, fields, circuit


_letters = st.sampled_from(list("RrCcLlVvIi") * 4 + ["E", "K"])
_names = st.builds(lambda letter, tail: letter + tail, _letters, st.sampled_from(["1", "2", "3", "a", "A", "_x"]))
_nodes = st.sampled_from(["0", "gnd", "GND", "a", "A", "b", "n1", "N1", "n2", "out", "x.y"])
_values = st.builds(lambda sign, m, s: sign + m + s, st.sampled_from(["", "", "", "-", "+"]),
                    st.sampled_from(["1", "4.7", ".5", "10", "2e3", "1.5E-3", "0"]),
                    st.sampled_from(["", "", "k", "K", "meg", "MEG", "m", "u", "n", "p", "f", "mil", "ohm"]))  # fmt: skip


@st.composite
def _line(draw) -> str:
    """A line of a flat deck: mostly plain cards, with comments, continuations, parameters and directives."""
    shape = draw(st.integers(0, 19))
    plain = " ".join([draw(_names), draw(_nodes), draw(_nodes), draw(_values)])
    if shape == 0:
        return draw(st.sampled_from(["* a comment", "", "*R9 a b 1k", ".param rv=2k cv=1n", ".op", ".tran 1u 1m",
                                     ".ac dec 10 1 1meg", "V9 a 0 DC 1 AC 1", "C9 b 0 1n IC=1", "K1 L1 L2 0.5",
                                     "E1 out 0 a b 2"]))  # fmt: skip
    if shape == 1:
        return "+ " + draw(st.sampled_from(["1k", "tc1=0.1", "ac 1", "ic=2"]))
    if shape == 2:
        return plain + draw(st.sampled_from([" ; note", " $ note", " // c"]))
    if shape == 3:
        return " ".join([draw(_names), draw(_nodes), draw(_nodes), draw(st.sampled_from(["{rv}", "{cv}", "{2*rv}"]))])
    return draw(st.sampled_from(["", "", " ", "  "])) + plain


@settings(max_examples=250, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(_line(), min_size=1, max_size=40))
def test_columns_and_cards_read_a_random_flat_deck_alike(lines):
    text = "\n".join(["random deck", *lines, ""])
    per_card, columns = _outcome(text, blocks=False), _outcome(text, blocks=True)
    assert per_card[:3] == columns[:3]
    if per_card[0] != "errors":
        assert per_card[3] == columns[3]


def _ladder(sections: int, tail: str = ".op") -> str:
    cards = ["V1 n0 0 DC 0 AC 1"]
    for k in range(sections):
        cards += [f"R{k} n{k} n{k + 1} 1k", f"C{k} n{k + 1} 0 1n"]
    return "\n".join(["ladder", *cards, tail, ""])


def test_a_big_deck_keeps_its_plain_cards_as_columns_until_its_elements_are_read():
    circuit = netc.parse(_ladder(1200), "deck.cir")
    stored = stored_elements(circuit)
    assert type(stored) is Elements and "2400 of them in columns" in repr(stored)  # V1 (AC 1) is not plain
    assert circuit.nodes[:3] == ("n0", "n1", "n2") and len(circuit.nodes) == 1201  # read from the columns
    assert not circuit.nonlinear and "2400 of them in columns" in repr(stored)
    elements = circuit.elements
    assert type(elements) is tuple and len(elements) == 2401 and circuit.elements is elements
    assert elements[1] == Resistor("R0", "n0", "n1", 1000.0)
    assert elements[2400].span == Span("deck.cir", 2402, 1)
    assert circuit.element("c1199") is elements[2400] and "0 of them in columns" in repr(stored)


def test_a_circuit_of_columns_is_equal_after_pickling_copying_and_replacing():
    circuit = netc.parse(_ladder(1100), "deck.cir")
    again = pickle.loads(pickle.dumps(circuit))
    assert type(stored_elements(again)) is tuple and again == circuit
    assert dataclasses.replace(circuit, title="t").elements is circuit.elements
    assert hash(again) == hash(circuit)


def test_threads_that_read_the_elements_at_once_see_the_same_objects():
    circuit = netc.parse(_ladder(3000), "deck.cir")
    seen = []
    threads = [threading.Thread(target=lambda: seen.append(circuit.elements)) for _ in range(4)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert len(seen) == 4 and all(elements is seen[0] for elements in seen)


def test_a_big_deck_with_a_duplicate_name_is_told_at_the_second_card():
    text = _ladder(1200).replace("R700 n700 n701 1k", "r5 n700 n701 1k")
    per_card, columns = _outcome(text, blocks=False), _outcome(text, blocks=True)
    assert per_card == columns
    assert columns[1] == [
        "deck.cir:1403:1: error: r5: the name is already used (at deck.cir:13:1) "
        "(element names must be unique, in any case)"
    ]  # fmt: skip  (R_k on line 3 + 2k)


def test_a_big_deck_of_columns_is_solved_as_its_cards_are():
    text = _ladder(1200, ".ac dec 5 1k 1meg")
    with _reading(blocks=False):
        freqs, reference = netc.ac(netc.parse(text))
    with _reading(blocks=True):
        circuit = netc.parse(text)
        assert type(stored_elements(circuit)) is Elements
        same, answer = netc.ac(circuit)
    assert np.array_equal(same, freqs) and answer.keys() == reference.keys() and len(reference) == 1201
    assert all(np.array_equal(answer[signal], reference[signal]) for signal in reference)


def test_the_blocks_node_numbers_are_the_numbers_of_their_node_names():
    """`Elements.node_numbers` (what the assembly reads) and the topology check's numbers agree with a name look-up,
    for blocks between elements made one by one, node words in any case and ground spelled gnd."""
    from netc.compiler.mna.unknowns import Unknowns
    from netc.netlist.element_store import Selection, positions_of, selected

    cards = ["V1 n0 0 DC 0 AC 1"]
    for k in range(600):
        cards += [f"R{k} N{k} n{k + 1} 1k", f"C{k} n{k + 1} {'gnd' if k % 3 else '0'} 1n"]
        if k % 200 == 100:
            cards += [f"E{k} x{k} 0 n{k} 0 2", f"R{k}x x{k} 0 1k"]
    with _reading(blocks=True):
        circuit = parse("\n".join(["ladder", *cards, ".op", ""]), "deck.cir")
    stored = stored_elements(circuit)
    assert type(stored) is Elements
    index = Unknowns(circuit)
    for cls, positions in positions_of(stored).items():
        chosen = selected(stored, positions)
        for end in ("n_pos", "n_neg"):
            names = [getattr(element, end) for element in stored.at(positions)]
            expected = index.node_array(names)
            if type(chosen) is Selection:
                assert np.array_equal(chosen.node_numbers(end, circuit.nodes, "0"), expected), (cls, end)
            assert np.array_equal(index.nodes(chosen, end), expected), (cls, end)
    single = topology._SINGLE_BRANCH
    element_index, roles, a, b = stored.numbered_branches(circuit.nodes, "0", single)
    named = (*circuit.nodes, "0")  # (index -1: ground)
    expected = branch_columns(list(stored), single)  # (every element made)
    assert (element_index, [named[i] for i in a], [named[j] for j in b], roles) == tuple(expected)
