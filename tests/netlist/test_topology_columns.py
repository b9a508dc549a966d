"""The numpy check of a big circuit's topology (`netc.netlist.topology._check_columns`) says what the per-item one says."""

from __future__ import annotations

from contextlib import contextmanager

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import netc
from netc.netlist import topology
from netc.netlist.diagnostics import NetlistError


@contextmanager
def _columns_from(elements: int):
    saved = topology._COLUMNS_FROM
    topology._COLUMNS_FROM = elements
    try:
        yield
    finally:
        topology._COLUMNS_FROM = saved


def _said(text: str) -> list[str]:
    try:
        diagnostics = netc.parse(text, "deck.cir").diagnostics
    except NetlistError as exc:
        diagnostics = exc.diagnostics
    return [f"{d.span}: {d.severity}: {d.message} ({d.hint})" for d in diagnostics]


_nodes = st.sampled_from(["0", "1", "2", "3", "4", "5", "6"])


@st.composite
def _card(draw, k: int) -> str:
    """Card ``k`` of a random circuit: every branch role, devices of several branches, controls and couplings."""
    a, b, c, d = (draw(_nodes) for _ in range(4))
    shape = draw(st.sampled_from(["R", "R", "C", "L", "V", "I", "E", "G", "F", "H", "O", "D", "Q", "K"]))
    return {
        "R": f"R{k} {a} {b} 1k", "C": f"C{k} {a} {b} 1n", "L": f"L{k} {a} {b} 1u", "V": f"V{k} {a} {b} 1",
        "I": f"I{k} {a} {b} 1m", "E": f"E{k} {a} {b} {c} {d} 2", "G": f"G{k} {a} {b} {c} {d} 1m",
        "F": f"F{k} {a} {b} V0 2", "H": f"H{k} {a} {b} V0 10", "O": f"E{k} {a} 0 opamp {b} {c}",
        "D": f"D{k} {a} {b} dmod", "Q": f"Q{k} {a} {b} {c} qmod", "K": f"K{k} L{k - 1} L{k - 2} 0.5",
    }[shape]  # fmt: skip


@st.composite
def _deck(draw) -> str:
    count = draw(st.integers(1, 14))
    cards = [draw(_card(k)) for k in range(1, count + 1)]
    return "\n".join(["random circuit", "V0 1 0 1", *cards, ".model dmod D", ".model qmod NPN", ""])


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_deck())
def test_the_numpy_check_says_what_the_per_item_check_says(text):
    with _columns_from(10**9):
        per_item = _said(text)
    with _columns_from(0):
        columns = _said(text)
    assert columns == per_item


def test_a_big_ladder_is_checked_with_numpy_and_its_dangling_end_found():
    cards = ["V1 n0 0 1"] + [f"R{k} n{k} n{k + 1} 1k" for k in range(6000)]
    circuit = netc.parse("ladder\n" + "\n".join(cards[:-1]) + "\nR5999 n5999 0 1k\nRx n3 dangling 1\n")
    assert topology._check_columns(circuit) is not None  # (not the per-item way)
    assert [w.message for w in circuit.warnings] == ["node 'dangling' has only one connection (Rx)"]


def test_a_big_circuit_without_faults_is_checked_without_making_its_elements(monkeypatch):
    """The check reads a store's columns; its element objects are made only to be named in a message."""
    from netc.netlist.element_store import Elements

    made = []
    materialized = Elements.materialized
    monkeypatch.setattr(Elements, "materialized", lambda self: made.append(1) or materialized(self))
    cards = ["V1 n0 0 1"] + [f"R{k} n{k} n{k + 1} 1k" for k in range(6000)] + ["R6000 n6000 0 1k"]
    circuit = netc.parse("ladder\n" + "\n".join(cards) + "\n")
    assert not circuit.diagnostics and made == []
    assert len(circuit.elements) == 6002 and made == [1]


def test_a_loop_of_sources_in_a_big_circuit_is_named_from_the_columns():
    cards = ["V1 n0 0 1"] + [f"R{k} n{k} n{k + 1} 1k" for k in range(6000)] + ["V2 0 n0 2", "V3 n6000 0 1"]
    said = _said("ladder\n" + "\n".join(cards) + "\n")
    assert said == ["deck.cir:6003:1: error: V1 and V2 form a loop of voltage sources; remove one or add a series "
                    "resistance (None)"]  # fmt: skip
