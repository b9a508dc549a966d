"""Errors people can act on: each names the card, says what is wrong in the user's terms and, where it can, the fix."""

from __future__ import annotations

import pytest

import netc
from netc.netlist.diagnostics import NetlistError
from tests.fuzz.corpus import mutated_samples
from tests.fuzz.oracle import run_pipeline

TAIL = "V1 1 0 1\nR1 1 0 1k\n"

#: (cards after TAIL, line, column, the message, words of the hint)
MISTAKES = [
    ("V2 1 0 2", 4, 1, "V1 and V2 form a loop of voltage sources; remove one or add a series resistance", None),
    ("Z1 1 0 1", 4, 1, "Z1: MESFETs are non-linear; netc compiles linear circuits", None),
    ("W1 1 0 1", 4, 1, "W1: current-controlled switches are non-linear; netc compiles linear circuits", None),
    (
        "%1 1 0 1",
        4,
        1,
        "%1: unknown element letter '%'; netc reads R, C, L, K, V, I, E, F, G, H, T, D, Q, M, J, B and X cards",
        None,
    ),
    ("R2 1 0", 4, 7, "R2: expected a value after the two nodes", None),
    ("E2 2 0 opamp 1", 4, 15, "E2: expected an inverting input node after the non-inverting input node", None),
    ("R2 1 0 {foo(1)}", 4, 9, "R2: unknown function 'foo'; netc knows sqrt, exp, log", None),
    ("R2 1 0 {width}", 4, 9, "R2: undefined parameter 'width' in {width}", "define it with .param"),
    ("F2 1 0 R1 2", 4, 1, "F2: the controlling source 'R1' is a resistor", "add a 0 V source in series"),
    ("K2 L9 L8 0.5", 4, 1, "K2: 'L9' names no element; K couples two inductors", None),
    ("X2 1 nosub", 4, 1, "X2: undefined subcircuit 'nosub'", ".include its file"),
    (".print v(9)", 4, 8, "v(9): no node '9' in the circuit", "its nodes: 1, 0"),
    (".ends", 4, 1, ".ends without .subckt", "delete it"),
    (".subckt s a\nR9 a 0 1", 4, 1, ".subckt s has no .ends", "add .ends s after its last card"),
    (".endc", 4, 1, ".endc without .control", "delete it"),
    (".foo", 4, 1, "unknown directive .foo", "check the spelling"),
    ("R2 1 0 1k\nR2 1 0 2k", 5, 1, "R2: the name is already used (at <string>:4:1)", "unique"),
    ("R2 1 0 {1k", 4, 8, "R2: '{' is never closed", None),
    (
        "E3 3 0 opamp 1 1",
        4,
        1,
        "E3: both inputs of the ideal op-amp are node '1', so its output is undefined",
        "different nodes",
    ),
    (
        "I2 2 0 1m",
        4,
        1,
        "node 2 reaches the rest of the circuit only through I2",
        "add a resistance from there to ground",
    ),
]


@pytest.mark.parametrize("cards, line, column, message, hint", MISTAKES)
def test_mistake_is_named_at_its_card_with_what_to_do(cards, line, column, message, hint):
    with pytest.raises(NetlistError) as caught:
        netc.parse("t\n" + TAIL + cards + "\n")
    diagnostic = caught.value.errors[0]
    assert (diagnostic.span.line, diagnostic.span.column) == (line, column)
    assert diagnostic.message.startswith(message), diagnostic.message
    if hint:
        assert hint in diagnostic.hint


def test_no_error_of_the_front_end_is_without_a_position():
    # a few hundred broken netlists: every error they raise has a file, a line and a column in the text
    for name, _, text in mutated_samples(200, seed=77):
        run_pipeline(text, filename=name)


def test_too_many_errors_stop_at_a_position():
    text = "t\n" + TAIL + "".join(f"R{k} 1 0 {{nope{k}}}\n" for k in range(150))
    with pytest.raises(NetlistError) as caught:
        netc.parse(text)
    last = caught.value.errors[-1]
    assert last.span is not None and "stopping here" in last.message and last.hint == "fix these first"
