"""The card grammar: it builds strictly, and malformed or unsupported cards fail at the right place."""

import pytest
from lark import Lark

import netc
from netc.netlist import syntax

GOOD = "V1 1 0 1\nR1 1 0 1k\n"


def test_grammar_builds_with_lark_strict_mode():
    pytest.importorskip("interegular")  # lark's strict mode needs it
    Lark.open("spice.lark", rel_to=syntax.__file__, parser="lalr", propagate_positions=True, strict=True)


def test_grammar_is_built_once():
    assert syntax.grammar() is syntax.grammar()


def test_expression_grammar_builds_with_lark_strict_mode():
    pytest.importorskip("interegular")
    from netc.netlist import expressions

    Lark.open("expressions.lark", rel_to=expressions.__file__, parser="lalr", strict=True)


def error_of(card, before=GOOD):
    with pytest.raises(netc.NetlistError) as caught:
        netc.parse("t\n" + before + card + "\n")
    [diagnostic] = caught.value.errors
    return diagnostic.span.line, diagnostic.span.column, diagnostic.message


@pytest.mark.parametrize(
    "card, column, message",
    [
        ("R2 1 2", 7, "R2: expected a value after the two nodes"),
        ("R2 1", 5, "R2: expected a node and a value after the first node"),
        ("R2", 3, "R2: expected two nodes and a value after the name"),
        ("R2 1 2 )", 8, "R2: expected a value after the two nodes, got ')'"),
        ("R2 1 2 1k 5", 11, "R2: unexpected '5' after the value"),
        ("C2 1 0 1u IC=", 14, "C2: expected a value after 'IC='"),
        ("R2 1 2 {a+b", 8, "R2: '{' is never closed"),
        ("R2 1 2 'x", 8, "R2: quote ' is never closed"),
        ("R2 1 2 {a{b}}", 8, "R2: braces cannot be nested inside an expression"),
        ("E1 1 0 opamp", 13, "E1: expected a non-inverting input node and an inverting input node after 'opamp'"),
        ("E1 1 0 2 3", 11, "E1: expected a gain after the four nodes"),
        ("G1 1 0 2", 9, "G1: expected a node and a transconductance after the three nodes"),
        ("F1 1 0 V1", 10, "F1: expected a gain after the controlling voltage source"),
        ("H1 1 0", 7, "H1: expected a controlling voltage source and a transresistance after the two nodes"),
        ("K1 L1 L2", 9, "K1: expected a coupling factor after the two inductor names"),
        ("X1", 3, "X1: expected a node and a subcircuit name after the name"),
        ("X1 a", 1, "X1: expected the pins and then the subcircuit name"),
        ("V2 1 0 sin(0 1", 11, "V2: '(' is never closed"),
        ("V2 1 0 sffm(0 1 1k)", 8, "V2: SFFM sources are not supported"),
        ("V2 1 0 pulse(0)", 8, "V2: PULSE takes 2 to 8 values, not 1"),
        ("V2 1 0 pwl(0 1 2)", 8, "V2: PWL needs time-value pairs"),
        ("V2 1 0 ac 1 2 3", 15, "V2: unexpected '3'"),
        (".tran 1u", 9, ".tran: expected a stop time after the time step"),
        (".ac dec 10 1", 13, ".ac: expected a stop frequency after the start frequency"),
        (".ac foo 10 1 2", 5, ".ac: unknown sweep type 'foo'"),
        (".ic x(1)=2", 5, ".ic: expected v(node)=value"),
        (".include", 9, ".include: expected a file name after .include"),
        ("R2 1 2 a+1", 8, "R2: 'a+1' is neither a value nor a parameter name"),
        ("R2 1 2 1k q=1u", 11, "R2: parameter 'q' is not supported"),
        (".param a", 9, ".param: expected '=' after 'a'"),
        ("V2 1 0 dc", 10, "V2: expected a value after 'dc'"),
        ("C2 1 0 1u ic", 13, "C2: expected '=' after 'ic'"),
        (".op 1", 5, ".op: unexpected '1'"),
    ],
)
def test_malformed_card_error_says_what_was_expected_where(card, column, message):
    line, found_column, found = error_of(card)
    assert (line, found_column) == (4, column)
    assert found.startswith(message)


@pytest.mark.parametrize(
    "card, message",
    [
        ("Z1 1 2 0 zmod", "Z1: MESFETs are non-linear"),
        ("S1 1 0 2 0 smod", "S1: voltage-controlled switches are non-linear"),
        ("W1 1 0 V1 wmod", "W1: current-controlled switches are non-linear"),
        ("O1 1 0 2 0 lmod", "O1: lossy transmission lines are distributed"),
        ("U1 1 2 0 umod", "U1: uniform RC lines are distributed"),
        ("A1 1 2 amod", "A1: XSPICE code models are not supported"),
        ("G1 1 0 TABLE {v(2)} = (0,0) (1,1)", "G1: TABLE sources are not supported"),
        ("Y1 1 0 2 0 ymod", "Y1: lossy transmission lines"),
        ("%1 1 0 1", "%1: unknown element letter '%'"),
        ("91 1 0 1", "91: unknown element letter '9'"),
    ],
)
def test_unsupported_device_is_refused_naming_the_element(card, message):
    line, column, found = error_of(card)
    assert (line, column) == (4, 1)
    assert found.startswith(message)


def test_several_errors_are_reported_together():
    with pytest.raises(netc.NetlistError) as caught:
        netc.parse("t\nV1 1 0 1\nR1 1 0\nS1 1 0 2 0 smod\nR2 1 0 {1+}\nR3 1 0 1k\n")
    assert [d.span.line for d in caught.value.errors] == [3, 4, 5]


def test_unknown_directive_is_an_error_as_in_ngspice():
    # ngspice 39: "unimplemented control card - error" for .foo
    line, column, message = error_of(".foo bar")
    assert (line, column) == (4, 1) and message == "unknown directive .foo"


@pytest.mark.parametrize("card", [".func f(x) {x*2}"])  # .if blocks are read (test_conditionals.py)
def test_directives_that_would_change_the_circuit_unseen_are_refused(card):
    assert error_of(card)[1] == 1


@pytest.mark.parametrize("card", [".plot tran v(1)", ".four 1k v(1)"])
def test_directives_netc_does_not_run_are_warned_and_ignored(card):
    ckt = netc.parse("t\n" + GOOD + card + "\n")
    [warning] = ckt.warnings
    assert (warning.span.line, warning.span.column) == (4, 1) and "ignored" in warning.message


def test_a_flood_of_bad_cards_stops_after_a_hundred_errors(monkeypatch):
    from netc.netlist import frontend

    parsed = []
    real = frontend.parse_card
    monkeypatch.setattr(frontend, "parse_card", lambda *a, **k: parsed.append(1) or real(*a, **k))
    with pytest.raises(netc.NetlistError) as caught:
        netc.parse("t\n" + "R1 1 {\n" * 20000)
    assert len(caught.value.errors) == 101 and "stopping" in caught.value.errors[-1].message
    assert len(parsed) <= 101  # it stops reading, it does not grind through all 20000 cards
