"""Lines to cards: title, comments, continuations with their source map, control blocks, .end, odd text."""

import pytest

import netc
from netc.netlist.diagnostics import LimitError
from netc.netlist.limits import Limits
from netc.netlist.preprocess import split_cards

RC = "V1 1 0 1\nR1 1 2 1k\nC1 2 0 1u\n"


def cards(text, **kw):
    diagnostics = []
    title, found = split_cards(text, "f.cir", diagnostics, **kw)
    return title, [c.text for c in found], diagnostics


def test_first_line_is_the_title_even_when_it_is_a_comment():
    assert netc.parse("* my circuit\n" + RC).title == "* my circuit"


def test_dot_title_replaces_the_first_line():
    assert netc.parse("first\n.title  The real one \n" + RC).title == "The real one"


def test_title_that_reads_as_a_card_is_warned_at_line_one():
    ckt = netc.parse("R1 1 0 1k\n" + RC.replace("R1 1 2 1k", "R2 1 2 1k"))
    [warning] = ckt.warnings
    assert (warning.span.line, warning.span.column) == (1, 1)
    assert "title" in warning.message
    assert not ckt.has_element("R1")  # SPICE swallowed it


def test_title_that_reads_as_a_directive_is_warned():
    assert "title" in netc.parse(".tran 1u 1m\n" + RC).warnings[0].message


@pytest.mark.parametrize("title", ["Critically damped series RLC (R = 2 sqrt(L/C))", "RC low-pass", "Vin test circuit"])
def test_ordinary_titles_are_not_warned(title):
    assert netc.parse(title + "\n" + RC).warnings == ()


# What ngspice 39 keeps of each line: `ngspice -b` on "c / LINE / V1 1 0 1" with
# `op` and `print @r1[resistance]` (1k$ x: "can't find model 'x'", so the $ stays).
@pytest.mark.parametrize(
    "line, kept",
    [
        ("R1 1 2 1k ; a comment", "R1 1 2 1k"),
        ("R1 1 2 5k;x", "R1 1 2 5k"),
        ("R1 1 2 7k $ x", "R1 1 2 7k"),
        ("R1 1 2 2k $x", "R1 1 2 2k"),
        ("R1 1 2 1k$ x", "R1 1 2 1k$ x"),
        ("R1 1 2 4k //x", "R1 1 2 4k"),
        ("R1 1 2 3k//x", "R1 1 2 3k"),
        ("R1 1 2 9k*x", "R1 1 2 9k*x"),
        ("R1 1 2 1k\t  ", "R1 1 2 1k"),
    ],
)
def test_end_of_line_comments_are_removed_as_ngspice_does(line, kept):
    assert cards("t\n" + line)[1] == [kept]


@pytest.mark.parametrize(
    "line", ["* star comment", "$ dollar comment", "   $dollar too", "// slashes", "; semicolon", "", "   "]
)
def test_comment_and_blank_lines_are_skipped(line):
    assert cards("t\n" + line + "\nR1 1 2 3")[1] == ["R1 1 2 3"]


def test_continuations_join_and_keep_each_piece_position():
    _, [card] = split_cards("t\nR1 1\n* between\n\n+  2\n  +\t1k\n", "f.cir", [])
    assert card.text == "R1 1 2 1k"
    assert (card.span_at(0).line, card.span_at(0).column) == (2, 1)  # R
    assert (card.span_at(5).line, card.span_at(5).column) == (5, 4)  # 2
    assert (card.span_at(7).line, card.span_at(7).column) == (6, 5)  # 1k, after two spaces, '+' and a tab
    assert (card.span_at(9).line, card.span_at(9).column) == (6, 7)  # just past the card


def test_error_in_a_continuation_points_at_its_line():
    with pytest.raises(netc.NetlistError) as caught:
        netc.parse("t\nV1 1 0 1\nR1 1 0\n+ {2*}\n")
    [diagnostic] = caught.value.errors
    # "+ {2*}": the operand missing after '*' belongs in column 6
    assert (diagnostic.span.line, diagnostic.span.column) == (4, 6)


def test_continuation_without_a_card_is_an_error():
    with pytest.raises(netc.NetlistError) as caught:
        netc.parse("t\n+ R1 1 0 1\n" + RC)
    [diagnostic] = caught.value.errors
    assert (diagnostic.span.line, diagnostic.span.column) == (2, 1)


def test_crlf_lone_cr_tabs_bom_and_unicode_spaces_are_handled():
    text = "\ufefftitle\r\nV1\t1 0 1\r\nR1 1\u00a02 1k\rC1 2 0 1u   \r\n"
    ckt = netc.parse(text)
    assert ckt.title == "title"
    assert [e.name for e in ckt.elements] == ["V1", "R1", "C1"]
    assert ckt.element("C1").span.line == 4


def test_control_block_is_skipped_with_a_warning():
    ckt = netc.parse("t\n" + RC + ".control\nrun\nplot v(2)\n.endc\n")
    [warning] = ckt.warnings
    assert warning.span.line == 5 and ".control" in warning.message


def test_a_control_block_without_endc_runs_to_the_end_of_the_file_with_a_warning():
    # issue 16, item 8: refused before; ngspice 39 warns "Missing .endc statement!" and skips the rest,
    # .end and the R9 after it included (pyspice's test_pole_zero.cir and ac-coupled-amplifier.cir end so)
    ckt = netc.parse("t\n" + RC + ".control\nrun\n.end\nR9 2 0 1k\n")
    assert not ckt.has_element("R9")
    skipped, unclosed = ckt.warnings
    assert (skipped.span.line, skipped.span.column) == (unclosed.span.line, unclosed.span.column) == (5, 1)
    assert unclosed.message.startswith(".control has no .endc")


def test_endc_without_control_is_an_error():
    with pytest.raises(netc.NetlistError):
        netc.parse("t\n" + RC + ".endc\n")


def test_end_stops_reading_and_text_after_it_is_warned():
    ckt = netc.parse("t\n" + RC + ".end\nR9 garbage\n")
    assert not ckt.has_element("R9")
    [warning] = ckt.warnings
    assert (warning.span.line, warning.span.column) == (6, 1) and "after .end" in warning.message


def test_comments_after_end_are_not_warned():
    assert netc.parse("t\n" + RC + ".END\n* notes\n\n").warnings == ()


def test_long_line_is_a_limit_error():
    with pytest.raises(LimitError):
        cards("t\nR1 1 2 " + "1" * 200, limits=Limits(max_line_length=100))


def test_long_card_is_a_limit_error():
    with pytest.raises(LimitError):
        cards("t\nR1 1\n" + "+ 2\n" * 100, limits=Limits(max_card_length=50))


def test_names_keep_odd_unicode():
    ckt = netc.parse("t\nV1 nœud 0 1\nR\u00e91 nœud 0 1k\n")
    assert ckt.nodes == ("nœud",) and ckt.elements[1].name == "R\u00e91"
