"""The fast constructor of two-terminal elements builds what the dataclass builds."""

import dataclasses

import pytest

from netc.netlist.diagnostics import Span
from netc.netlist.elements import (
    CCCS,
    VCVS,
    Capacitor,
    CurrentSource,
    Inductor,
    MutualInductance,
    Resistor,
    VoltageSource,
    two_terminal_builder,
)


@pytest.mark.parametrize("cls", [Resistor, Capacitor, Inductor, VoltageSource, CurrentSource])
def test_the_builder_makes_the_element_the_constructor_makes(cls):
    built = two_terminal_builder(cls)("X1", "a", "0", 2.5, ("f.cir", 3, 4))
    made = cls("X1", "a", "0", 2.5, span=Span("f.cir", 3, 4))
    assert built == made and hash(built) == hash(made) and repr(built) == repr(made)
    assert built.span == made.span and type(built.span) is Span and str(built.span) == "f.cir:3:4"
    assert dataclasses.astuple(built) == dataclasses.astuple(made)
    with pytest.raises(dataclasses.FrozenInstanceError):
        built.name = "X2"


@pytest.mark.parametrize("cls", [VCVS, CCCS, MutualInductance])
def test_the_builder_refuses_a_class_of_another_shape(cls):
    with pytest.raises(TypeError):
        two_terminal_builder(cls)
