"""Conditional netlists (.if/.elseif/.else/.endif) as ngspice 39 reads them."""

import pytest

import netc

from .ngspice_probe import device_values, needs_ngspice

# Checked with ngspice 39 (`op`, then `print @r...[resistance]`); NGSPICE_VALUES holds what it printed.
# Top level: nested blocks, `=` as equality, a parameter defined below the block. In the subcircuit the
# condition uses the instance's parameter, so X1 and X2 take different branches; X3 takes an instance.
DECK = """.param select = 3
V1 1 0 1
.if (select == 1)
R1 1 0 1
.elseif (select == 2)
R1 1 0 10
.elseif (select == 3)
.if (select2 = 1)
R1 1 0 100
.elseif (select2 = 3)
R1 1 0 300
.else
R1 1 0 400
.endif
.else
R1 1 0 10000
.endif
.param select2 = 3
X1 1 0 sub sel=1
X2 1 0 sub sel=2
X3 1 0 sub sel=5
.subckt sub a b sel=0
.if (sel == 1)
R1 a b 1k
.elseif (sel*2 > 3 && sel != 5)
R1 a b 3k
.else
Xi a b inner
.endif
.ends
.subckt inner p q
R1 p q 2k
.ends
"""
NGSPICE_VALUES = {"R1": 300.0, "X1.R1": 1e3, "X2.R1": 3e3, "X3.Xi.R1": 2e3}


def test_the_branch_taken_is_ngspices():
    # issue 16, item 8: .if was refused ("conditional netlists (.if/.else/.endif) are not supported")
    ckt = netc.parse("t\n" + DECK)
    assert {e.name: e.value for e in ckt.elements if e.name != "V1"} == NGSPICE_VALUES
    assert ckt.instances == ("X1", "X2", "X3", "X3.Xi") and not ckt.warnings


@needs_ngspice
@pytest.mark.ngspice
def test_conditionals_agree_with_ngspice():
    queries = {"R1": "@r1[resistance]", "X1.R1": "@r.x1.r1[resistance]", "X2.R1": "@r.x2.r1[resistance]",
               "X3.Xi.R1": "@r.x3.xi.r1[resistance]"}  # fmt: skip
    found = device_values(DECK, list(queries.values()))
    assert {name: found[query] for name, query in queries.items()} == NGSPICE_VALUES


def test_directives_in_a_branch_not_taken_are_dropped():
    # ngspice 39 runs the .ac of the branch taken (100 Hz here)
    text = "t\n.param a=1\nV1 1 0 dc 1 ac 1\nR1 1 0 1k\n.if (a == 1)\n.ac lin 1 100 100\n.else\n.ac lin 1 1e4 1e4\n.endif\n"
    [sweep] = netc.parse(text).analyses
    assert (sweep.fstart, sweep.fstop) == (100.0, 100.0)


def test_a_param_inside_a_block_counts_whatever_the_condition_as_in_ngspice():
    # ngspice 39: r = 3k, from the .else branch not taken, since .param is read wherever it is
    text = "t\n.param a=1\nV1 1 0 1\n.if (a == 1)\n.param r=1k\n.else\n.param r=3k\n.endif\nR1 1 0 {r}\n"
    ckt = netc.parse(text)
    assert ckt.element("R1").resistance == 3e3
    assert [(w.span.line, w.message.split(" (")[0]) for w in ckt.warnings if ".param inside" in w.message] == [
        (5, ".param inside .if"),
        (7, ".param inside .if"),
    ]


@needs_ngspice
@pytest.mark.ngspice
def test_the_unconditional_param_agrees_with_ngspice():
    cards = ".param a=1\nV1 1 0 1\n.if (a == 1)\n.param r=1k\n.else\n.param r=3k\n.endif\nR1 1 0 {r}\n"
    assert device_values(cards, ["@r1[resistance]"])["@r1[resistance]"] == 3e3


@pytest.mark.parametrize(
    "cards, line, column, message",
    [
        (".if sel == 1\nR1 1 0 1\n.endif", 3, 5, ".if: expected a condition in parentheses"),
        (".if (zz == 1)\nR1 1 0 1\n.endif", 3, 6, "undefined parameter 'zz'"),
        (".if (1)\nR1 1 0 1\n.else\nR1 1 0 2\n.elseif (1)\n.endif", 7, 1, ".elseif after the .else of the .if at"),
        (".else\n.endif", 3, 1, ".else without .if"),
        (".if (1)\nR1 1 0 1", 3, 1, ".if has no .endif"),
        (".subckt s a\n.if (1)\nR1 a 0 1\n.ends\nX1 1 s", 4, 1, ".if has no .endif before .ends s"),
        (".if (1 +)\n.endif", 3, 9, ".if: incomplete expression"),
        (".if (1)\nR1 1 0 1\n.endif now", 5, 8, ".endif: unexpected 'now'"),
    ],
)
def test_a_broken_block_is_an_error_where_it_breaks(cards, line, column, message):
    with pytest.raises(netc.NetlistError) as caught:
        netc.parse(f"t\nV1 1 0 1\n{cards}\n")
    diagnostic = caught.value.errors[0]  # (.else without .if is followed by .endif without .if)
    assert (diagnostic.span.line, diagnostic.span.column) == (line, column)
    assert message in diagnostic.message


def test_comparisons_and_logic_are_expressions_too():
    # ngspice 39: {(2<>3)+(1+1==2)+(!0+1)} = 4, ((3>=3)+(2<=1)) = 1
    ckt = netc.parse("t\nV1 1 0 1\nR1 1 0 {(2<>3)+(1+1==2)+(!0+1)}\nR2 1 0 {(3>=3)+(2<=1)+(1 == 1 == 1)}\n")
    assert (ckt.element("R1").resistance, ckt.element("R2").resistance) == (4.0, 2.0)
