"""Whole decks read with the fast path and with the grammar alone give the same circuit, or the same errors.

The fast path (`netc.netlist.fastpath`) and the bulk steps after it (the
flattening of plain cards, the quick scans that skip passes a circuit has
nothing for) must change nothing a user can see: the elements, the node
names and their spelling, the warnings (dangling nodes, negative values,
traps of scale factors) and the positioned errors (duplicates, loops of
sources, floating parts).
"""

from __future__ import annotations

import pytest
from hypothesis import Phase, given, settings
from hypothesis import strategies as st

from netc.netlist import frontend
from netc.netlist.diagnostics import NetlistError

NODES = ["0", "gnd", "GND", "a", "A", "b", "n1", "N1", "out", "p", "f1", "y"]
VALUES = ["1", "1k", "2.2K", "10m", "10M", "1meg", "1f", "5p", "3u", "-2", "1e3", "0", "4n", "1e-9"]


@st.composite
def card(draw, index: int, *, clean: bool) -> str:
    """A card of every element letter; ``clean``: none of the choices that make an error (a repeated name,
    a controlling source that is not there, the ``10M`` trap)."""
    letter = draw(st.sampled_from("RrCcLlVvIiEeGgFfHh"))
    number = index if clean else draw(st.sampled_from([index, index, index, 0]))
    name = f"{letter}{draw(st.sampled_from(['', 'x', 'X']))}{number}"
    nodes = [draw(st.sampled_from(NODES)) for _ in range(4 if letter in "EeGg" else 2)]
    if letter in "FfHh":
        nodes.append(draw(st.sampled_from(["Vc", "vc", "VC"] if clean else ["V0", "v1", "Vx2", "R3"])))
    tail = draw(st.sampled_from([value for value in VALUES if not clean or value != "10M"]))
    if letter in "VvIi":
        tail = draw(
            st.sampled_from([tail, f"DC {tail}", f"DC {tail} AC 1", f"AC 1 {tail}", f"{tail} PULSE(0 1 0 1u 1u 1 2)"])
        )
    return " ".join([name, *nodes, tail])


@st.composite
def deck(draw) -> str:
    clean = bool(draw(st.integers(0, 4)))  # most decks: no card in error, every node tied to ground
    count = draw(st.integers(1, 14))
    cards = [draw(card(k, clean=clean)) for k in range(count)]
    if clean:
        cards += [f"Rtie{k} {node} 0 1k" for k, node in enumerate(NODES[3:])] + ["Vc a 0 DC 0"]
    saves = [".save v(a) i(Vc)"] if clean else [".save v(a) i(V0)"]
    cards += draw(st.sampled_from([[], [".ac dec 10 1 1k"], [".tran 1u 1m"], saves]))
    return "\n".join(["random deck", *cards, ".end", ""])


def _read(text: str):
    """The circuit of ``text``, or the diagnostics of its error."""
    try:
        return frontend.parse(text, "deck.cir")
    except NetlistError as exc:
        return exc.diagnostics


@settings(max_examples=40, deadline=None)
@given(deck())
def test_a_deck_reads_the_same_through_the_fast_path_and_through_the_grammar(text):
    fast = _read(text)
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(frontend, "fast_elements", lambda cards: [None] * len(cards))
        general = _read(text)
    assert fast == general


def test_the_random_decks_mostly_read_without_an_error():
    """The property above compares circuits, not only errors, for most decks.

    The same 40 decks under every hypothesis profile (derandomized), so the
    count is a fact about the generator, not a draw.
    """
    read = []

    @settings(max_examples=40, derandomize=True, database=None, deadline=None, phases=[Phase.generate])
    @given(deck())
    def collect(text):
        read.append(not isinstance(_read(text), tuple))

    collect()
    assert len(read) == 40
    assert sum(read) >= 20
