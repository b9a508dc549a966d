"""Every resource limit: hostile input stops with a LimitError at the card, before the work; raising the limit lets it through.

No timings are asserted: "before the work" is shown by making the expensive
stage fail if it is reached (monkeypatch) or by counting what was read.
"""

from __future__ import annotations

import dataclasses

import pytest

import netc
from netc.netlist import frontend, includes
from netc.netlist.diagnostics import LimitError, NetlistError
from netc.netlist.limits import Limits

TAIL = "V1 1 0 1\nR1 1 0 1k\n"


def limit_error(text: str, **limits) -> tuple[int, int, str, str]:
    """The one error of parsing ``text`` with the given limits: (line, column, message, hint)."""
    with pytest.raises(LimitError) as caught:
        netc.parse(text, limits=Limits(**limits))
    [diagnostic] = caught.value.errors
    return diagnostic.span.line, diagnostic.span.column, diagnostic.message, diagnostic.hint


def never(*args, **kwargs):
    raise AssertionError("the expensive stage was reached")


def test_every_limit_has_a_test_here():
    tested = {
        "max_file_bytes", "max_total_bytes", "max_includes", "max_include_depth", "max_line_length",
        "max_card_length", "max_expression_length", "max_expression_depth", "max_param_depth",
        "max_subckt_depth", "max_elements", "max_instances", "max_param_evaluations", "max_points",
    }  # fmt: skip
    assert {f.name for f in dataclasses.fields(Limits)} == tested


def test_defaults_let_the_course_samples_and_a_long_flat_netlist_through():
    limits = Limits()
    assert limits.max_elements >= 10**6 and limits.max_instances >= 10**5 and limits.max_points >= 10**6
    text = "big\nV1 1 0 1\n" + "".join(f"R{k} {k} {k + 1} 1k\nC{k} {k + 1} 0 1n\n" for k in range(1, 5001))
    assert len(netc.parse(text).elements) == 10001


# ---- sizes of the text -------------------------------------------------------------------


def test_text_larger_than_the_file_limit_is_refused_before_it_is_split(monkeypatch):
    monkeypatch.setattr(frontend, "split_cards", never)
    line, column, message, hint = limit_error("t\n" + TAIL * 100, max_file_bytes=1000)
    assert (line, column) == (1, 1) and "larger than 1000 bytes" in message and "max_file_bytes" in hint


def test_file_larger_than_the_limit_is_refused_before_it_is_read(tmp_path):
    path = tmp_path / "big.cir"
    path.write_text("t\n" + TAIL * 100)
    with pytest.raises(NetlistError) as caught:
        netc.load(path, limits=Limits(max_file_bytes=1000))
    assert "larger than 1000 bytes" in str(caught.value)


def test_long_title_line_is_a_limit_error_at_line_1():
    line, column, message, hint = limit_error("x" * 2000 + "\n" + TAIL, max_line_length=1000)
    assert (line, column) == (1, 1) and message == "the title line is longer than 1000 characters"
    assert "max_line_length" in hint
    assert netc.parse("x" * 2000 + "\n" + TAIL, limits=Limits(max_line_length=5000)).title == "x" * 2000


def test_long_line_is_a_limit_error_at_its_line():
    line, column, message, hint = limit_error("t\n" + TAIL + "R2 1 0 1" + " " * 2000 + "\n", max_line_length=1000)
    assert (line, column, message) == (4, 1, "the line is longer than 1000 characters") and "'+'" in hint


def test_long_card_made_of_continuations_is_a_limit_error_at_the_card():
    pieces = "".join("+ v(1)\n" for _ in range(400))
    line, column, message, _ = limit_error("t\n" + TAIL + ".print\n" + pieces, max_card_length=1000)
    assert (line, column) == (4, 1) and message.startswith(".print: the card with its '+' continuations is longer")


# ---- includes ----------------------------------------------------------------------------


def include_tree(folder, fanout: int, levels: int):
    """f0.inc holds one resistor; f{k}.inc includes f{k-1}.inc ``fanout`` times (distinct names are not needed)."""
    (folder / "f0.inc").write_text("Rleaf 1 0 1\n")
    for k in range(1, levels + 1):
        (folder / f"f{k}.inc").write_text(f".include f{k - 1}.inc\n" * fanout)
    return folder / f"f{levels}.inc"


def test_include_bomb_stops_at_the_include_limit_without_reading_on(tmp_path, monkeypatch):
    top = include_tree(tmp_path, fanout=10, levels=8)  # 10**8 inclusions if nothing stopped it
    reads = []
    real = includes.read_text
    monkeypatch.setattr(includes, "read_text", lambda *a, **k: reads.append(a[0]) or real(*a, **k))
    main = tmp_path / "main.cir"
    main.write_text(f"t\n{TAIL}.include {top.name}\n")
    with pytest.raises(LimitError) as caught:
        netc.load(main, limits=Limits(max_includes=50))
    [diagnostic] = caught.value.errors
    assert diagnostic.message == "more than 50 files included, repeats counted" and "max_includes" in diagnostic.hint
    assert diagnostic.span.file.endswith(".inc") and diagnostic.span.column == 1
    assert len(reads) == 50


def test_included_text_adding_up_past_the_total_is_a_limit_error_at_the_include(tmp_path):
    (tmp_path / "part.inc").write_text("* " + "x" * 600 + "\n")
    main = tmp_path / "main.cir"
    main.write_text(f"t\n{TAIL}.include part.inc\n.include part.inc\n")
    assert netc.load(main, limits=Limits(max_total_bytes=2000)).has_element("R1")
    main.write_text(f"t\n{TAIL}" + ".include part.inc\n" * 4)
    with pytest.raises(LimitError) as caught:
        netc.load(main, limits=Limits(max_total_bytes=2000))
    [diagnostic] = caught.value.errors
    # main is 92 characters, each include 603: the fourth include (line 7) passes 2000
    assert (diagnostic.span.line, diagnostic.span.column) == (7, 1)
    assert "add up to more than 2000 bytes" in diagnostic.message


def test_include_depth_is_a_limit_error_at_the_deepest_include_card(tmp_path):
    for k in range(10):
        (tmp_path / f"d{k}.inc").write_text(f"* level {k}\n.include d{k + 1}.inc\n")
    (tmp_path / "d10.inc").write_text("R2 1 0 1\n")
    main = tmp_path / "main.cir"
    main.write_text(f"t\n{TAIL}.include d0.inc\n")
    with pytest.raises(LimitError) as caught:
        netc.load(main, limits=Limits(max_include_depth=4))
    [diagnostic] = caught.value.errors
    assert diagnostic.span.file == str(tmp_path / "d3.inc") and (diagnostic.span.line, diagnostic.span.column) == (2, 1)
    assert diagnostic.message == "includes nested deeper than 4 files"
    assert netc.load(main, limits=Limits(max_include_depth=11)).has_element("R2")


def test_include_cycle_is_an_error_not_a_limit(tmp_path):
    (tmp_path / "a.inc").write_text(".include b.inc\n")
    (tmp_path / "b.inc").write_text("R2 1 0 1\n.include a.inc\n")
    main = tmp_path / "main.cir"
    main.write_text(f"t\n{TAIL}.include a.inc\n")
    with pytest.raises(NetlistError) as caught:
        netc.load(main)
    [diagnostic] = caught.value.errors
    assert not isinstance(caught.value, LimitError)
    assert diagnostic.span.file == str(tmp_path / "b.inc") and diagnostic.span.line == 2
    assert "this include would loop: main.cir -> a.inc -> b.inc -> a.inc" in diagnostic.message


# ---- expressions and parameters ------------------------------------------------------------


def test_long_expression_is_a_limit_error_at_its_first_character():
    line, column, message, hint = limit_error(
        "t\n" + TAIL + "R2 1 0 {" + "1+" * 600 + "1}\n", max_expression_length=1000
    )
    assert (line, column) == (4, 9) and "longer than 1000 characters" in message and message.startswith("R2: ")


def test_deep_expression_is_a_limit_error_before_it_is_parsed(monkeypatch):
    from netc.netlist import expressions

    monkeypatch.setattr(expressions, "_parser", never)  # parentheses are counted first
    line, column, message, _ = limit_error("t\n" + TAIL + "R2 1 0 {" + "(" * 50 + "1" + ")" * 50 + "}\n",
                                           max_expression_depth=40)  # fmt: skip
    assert (line, column) == (4, 9) and "nests deeper than 40 levels" in message


def test_a_long_sum_is_not_mistaken_for_deep_nesting():
    terms = "+".join(["1"] * 500)
    assert netc.parse("t\n" + TAIL + "R2 1 0 {" + terms + "}\n").element("R2").resistance == 500.0


def test_deep_expressions_evaluate_without_python_recursion():
    # 990 nested unary minus: a recursive evaluator would pass Python's recursion limit (1000) under pytest
    text = "t\n" + TAIL + "R2 1 0 {" + "-" * 990 + "2}\n"
    assert netc.parse(text).element("R2").resistance == 2.0


def test_parameter_chain_deeper_than_the_limit_is_an_error_at_the_parameter():
    chain = "".join(f".param p{k}={{p{k + 1}+1}}\n" for k in range(30)) + ".param p30=1\n"
    line, column, message, _ = limit_error("t\n" + chain + "V1 1 0 1\nR1 1 0 {p0}\n", max_param_depth=10)
    assert line == 12 and column == 8 and "more than 10 deep" in message
    assert netc.parse("t\n" + chain + "V1 1 0 1\nR1 1 0 {p0}\n").element("R1").resistance == 31.0


def test_parameter_cycle_is_an_error_at_a_parameter_of_the_cycle():
    with pytest.raises(NetlistError) as caught:
        netc.parse("t\n.param a={b} b={a}\n" + TAIL)
    [diagnostic] = caught.value.errors
    assert (diagnostic.span.line, diagnostic.span.column) == (2, 8)
    assert "parameters refer to each other in a cycle: a -> b -> a" in diagnostic.message


# ---- the hierarchy ------------------------------------------------------------------------


def bomb(levels: int, leaf: str, *, fanout: int = 10, params: str = "") -> str:
    """``levels`` of subcircuits each placing the one below ``fanout`` times; ``leaf`` is the bottom's body.

    Line 1 is the title, ``s0`` takes 2 lines plus its body, then each ``s{k}`` takes 12 lines:
    its ``.subckt`` line, X0 ... X9 and ``.ends``.
    """
    text = [f"t\n.subckt s0 a{params}\n{leaf}.ends\n"]
    for k in range(1, levels + 1):
        text.append(f".subckt s{k} a\n" + "".join(f"X{j} a s{k - 1}\n" for j in range(fanout)) + ".ends\n")
    return "".join(text) + TAIL + f"Xtop 1 s{levels}\n"


def test_element_bomb_is_refused_before_expanding(monkeypatch):
    monkeypatch.setattr(frontend, "flatten", never)
    line, column, message, hint = limit_error(bomb(12, "R1 a 0 1\nR2 a 0 1\n"), max_elements=10**6, max_instances=10**9)
    # an s6 instance holds 2 * 10**6 elements and each of its X cards adds 200000: X5 passes 10**6;
    # s6 starts at line 2 + 4 + 5 * 12 = 66, its X5 is line 72
    assert message == "X5: the circuit would expand to more than 1000000 elements; this instance alone adds 200000"
    assert (line, column) == (72, 1) and "max_elements" in hint


def test_instance_bomb_of_empty_subcircuits_is_refused_before_expanding(monkeypatch):
    monkeypatch.setattr(frontend, "flatten", never)
    line, column, message, hint = limit_error(bomb(12, ""), max_instances=1000)
    # each X card of s3 adds 1 + 110 instances: X9 passes 1000; s3 starts at line 4 + 2 * 12 = 28, its X9 is line 38
    assert (
        message == "X9: the circuit would expand to more than 1000 subcircuit instances; this instance alone adds 111"
    )
    assert (line, column) == (38, 1) and "max_instances" in hint


def test_parameter_bomb_is_refused_before_expanding(monkeypatch):
    monkeypatch.setattr(frontend, "flatten", never)
    params = " params: " + " ".join(f"q{k}=1" for k in range(100))
    line, _, message, hint = limit_error(bomb(4, "R1 a 0 {q1}\n", params=params), max_param_evaluations=100_000)
    # an s3 instance evaluates 1000 s0 instances * 100 parameters; the X1 of s4 (line 5 + 3 * 12 + 2) passes 100000
    assert message.startswith("X1: the circuit would expand to more than 100000 parameter evaluations")
    assert line == 43 and "max_param_evaluations" in hint


def test_raised_hierarchy_limits_let_a_big_hierarchy_through():
    text = bomb(3, "R1 a 0 1\n")
    assert len(netc.parse(text).elements) == 1002
    with pytest.raises(LimitError):
        netc.parse(text, limits=Limits(max_elements=500))
    assert len(netc.parse(text, limits=Limits(max_elements=1002)).elements) == 1002


def test_flat_element_count_is_a_limit_error_at_the_first_element_past_it():
    text = "t\nV1 1 0 1\n" + "".join(f"R{k} 1 0 1k\n" for k in range(20))
    line, column, message, _ = limit_error(text, max_elements=10)
    assert (line, column) == (12, 1) and "more than 10 elements" in message


def test_deep_subcircuit_nesting_is_a_limit_error_at_an_instance():
    defs = "".join(f".subckt n{k} a\nX1 a n{k + 1}\n.ends\n" for k in range(30)) + ".subckt n30 a\nR1 a 0 1\n.ends\n"
    line, _, message, hint = limit_error("t\n" + defs + TAIL + "Xtop 1 n0\n", max_subckt_depth=10)
    assert "nest deeper than 10 levels" in message and "max_subckt_depth" in hint
    assert netc.parse("t\n" + defs + TAIL + "Xtop 1 n0\n").has_element("Xtop" + ".X1" * 30 + ".R1")


# ---- analyses ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "card, message",
    [
        (".ac dec 100000000 1 1meg", ".ac: 6e+08 frequencies from 1 Hz to 1e+06 Hz are more than 1000000 points"),
        (
            ".ac oct 1e8 1 1k",
            ".ac: 9.97e+08 frequencies from 1 Hz to 1000 Hz are more than 1000000 points",
        ),  # log2(1000) = 9.97
        (".ac lin 2000000 1 1meg", ".ac: 2e+06 frequencies from 1 Hz to 1e+06 Hz are more than 1000000 points"),
        (".dc V1 0 1 1e-9", ".dc: 1e+09 values of V1 from 0 to 1 are more than 1000000 points"),
        (".tran 1f 1", ".tran: 1e+15 steps of 1e-15 s from 0 s to 1 s are more than 1000000 points"),
    ],
)
def test_analysis_with_too_many_points_is_a_limit_error_at_its_card(card, message):
    line, column, found, hint = limit_error("t\n" + TAIL + card + "\n", max_points=10**6)
    assert (line, column, found) == (4, 1, message) and "max_points" in hint


def test_analyses_within_the_point_limit_are_accepted():
    ckt = netc.parse("t\n" + TAIL + ".ac dec 1000 1 1g\n.tran 1n 1m\n.dc V1 0 1 1u\n")
    assert len(ckt.analyses) == 3


def test_a_long_print_list_keeps_its_order_and_each_signal_once():
    # outputs are kept in a dict: a list's membership test made 20000 signals take minutes
    nodes = "".join(f"R{k} {k} {k + 1} 1\n" for k in range(1, 100)) + "R0 100 0 1\n"
    signals = [f"v({a},{b})" for a in range(1, 101) for b in range(1, 101)]
    pieces = "".join("+ " + " ".join(signals[i : i + 50]) + "\n" for i in range(0, len(signals), 50))
    ckt = netc.parse("t\nV1 1 0 1\n" + nodes + ".print " + pieces + ".print v(1,1) v(2,2)\n")
    assert [str(s) for s in ckt.outputs] == signals


def test_thousands_of_parallel_sources_name_100_loops_then_count_the_rest():
    text = "t\nR1 1 0 1\n" + "".join(f"V{k} 1 0 1\n" for k in range(1, 3001))
    with pytest.raises(NetlistError) as caught:
        netc.parse(text)
    errors = caught.value.errors
    assert len(errors) == 101 and errors[0].message.startswith("V1 and V2 form a loop of voltage sources")
    assert errors[-1].message == "... and 2899 more loops of voltage-defined branches, the last closed by V3000"
    assert errors[-1].span.line == 3002


def test_each_floating_part_is_reported_at_its_first_element():
    text = "t\nV1 1 0 1\nR1 1 0 1\n" + "".join(f"R{k} a{k} b{k} 1\n" for k in range(2, 2002))
    with pytest.raises(NetlistError) as caught:
        netc.parse(text)
    floating = [d for d in caught.value.errors if "not connected to ground" in d.message]
    assert [d.span.line for d in floating] == list(range(4, 2004))
