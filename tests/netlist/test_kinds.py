"""The element-kind specification agrees with the classes, the grammar and itself."""

import dataclasses
import re
from pathlib import Path

import pytest

from netc.netlist import kinds
from netc.netlist.elements import Element
from netc.netlist.kinds import KIND_NAMED, KINDS, ElementKind

GRAMMAR = (Path(kinds.__file__).parent / "spice.lark").read_text(encoding="utf-8")


def example(kind: ElementKind) -> Element:
    """An element of ``kind`` whose attributes are all distinct strings or numbers."""
    values = {}
    for number, field in enumerate(dataclasses.fields(kind.cls)):
        if field.name == "span":
            continue
        values[field.name] = f"n{number}" if field.type in ("str", "str | None") else float(number)
    return kind.cls(**values)


@pytest.mark.parametrize("kind", KINDS, ids=lambda kind: kind.name)
def test_every_field_names_an_attribute_of_the_class(kind):
    attributes = {field.name for field in dataclasses.fields(kind.cls)}
    named = [f.attribute for f in kind.fields if f.attribute]
    named += [p.attribute for p in kind.params if kind.resolve is None and not (p.ignored or p.refused)]
    named += [name for branch in kind.branches for name in (branch.pos, branch.neg)]
    assert set(named) <= attributes and (kind.value is None or kind.value in attributes)


@pytest.mark.parametrize("kind", [k for k in KINDS if not k.instance], ids=lambda kind: kind.name)
def test_the_node_fields_are_the_elements_nodes_in_class_order(kind):
    element = example(kind)
    assert element.nodes == tuple(getattr(element, name) for name in kind.nodes)
    order = [field.name for field in dataclasses.fields(kind.cls)]
    assert list(kind.nodes) == sorted(kind.nodes, key=order.index)


@pytest.mark.parametrize("kind", [k for k in KINDS if not k.instance], ids=lambda kind: kind.name)
def test_every_kind_has_a_grammar_alternative_aliased_by_its_name(kind):
    assert re.search(rf"^\s*(card:|\|)\s*{kind.letter}NAME\b.*->\s*{kind.name}\s*$", GRAMMAR, re.MULTILINE)


def test_kinds_are_named_once_and_references_name_kinds():
    assert len(KIND_NAMED) == len(KINDS)
    assert {f.target for kind in KINDS for f in kind.refs if f.target} <= set(KIND_NAMED)


def test_refused_letters_are_not_letters_netc_reads():
    assert not set(kinds.REFUSED_LETTERS) & {letter.lower() for letter in kinds.LETTERS}


def test_an_ideal_op_amp_is_a_norator_and_a_nullator_and_a_finite_one_a_controlled_source():
    opamp = KIND_NAMED["opamp"]
    ideal, finite = opamp.cls("E1", "o", "0", "p", "m"), opamp.cls("E1", "o", "0", "p", "m", 1e5)
    assert opamp.branches_of(ideal) == [("o", "0", "norator"), ("p", "m", "nullator")]
    assert opamp.branches_of(finite) == [("o", "0", "voltage"), ("p", "m", "sense")]


def test_the_plain_kinds_are_those_a_fixed_number_of_words_reads():
    assert {k.name for k in KINDS if k.plain} == {
        "resistor", "capacitor", "inductor", "mutual", "vsource", "isource", "vcvs", "vccs", "cccs", "ccvs",
    }  # fmt: skip


@pytest.mark.parametrize("kind", [k for k in KINDS if k.resolve], ids=lambda kind: kind.name)
def test_a_kinds_resolve_turns_every_parameter_into_attributes_of_the_class(kind):
    from netc.netlist.resistors import Conditions

    values = {kind.value: 2.0} | {p.attribute: 1.0 for p in kind.params if p.attribute}
    found, _ = kind.resolve(values, Conditions(), "X: ", None)
    assert set(found) <= {field.name for field in dataclasses.fields(kind.cls)}
