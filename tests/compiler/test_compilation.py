"""The compilation a caller holds, the lean model, and the named-signal lookups they share."""

import dataclasses
import functools
from pathlib import Path

import numpy as np
import pytest

import netc
import netc.compiler.compilation as compilation
from netc.compiler import CircuitModel, Compilation, StateSpace, TransferFunctions
from netc.netlist.diagnostics import CircuitError

SAMPLES = Path(__file__).resolve().parents[2] / "samples"
RLC = SAMPLES / "course_series_rlc_ic_vc.cir"

TWO_OUTPUTS = """series RLC with two outputs
V1 1 0 DC 0 AC 1
R1 1 2 3
C1 3 0 0.5 IC=2
L1 2 3 1
.print tran v(3) i(L1)
"""


@pytest.fixture
def reductions(monkeypatch):
    """Every reduction the compiler runs, counted."""
    calls = []
    real = compilation.reduce_circuit

    def counted(circuit, outputs=None, **options):
        calls.append(outputs)
        return real(circuit, outputs, **options)

    monkeypatch.setattr(compilation, "reduce_circuit", counted)
    return calls


def test_compile_then_tf_through_a_held_compilation_reduce_once(reductions):
    circuit = netc.load(RLC)
    held = netc.compilation(circuit)
    model = netc.compile(held)
    (h,) = netc.transfer_functions(held)
    netc.ode(held)
    netc.transfer_functions(model)  # a circuit's model answers through its compilation
    assert len(reductions) == 1
    assert model.compilation is held and h.poles.real.tolist() == [-2.0, -1.0]
    # nothing is kept on the circuit: it holds its fields and its own cached lookups only
    own = {f.name for f in dataclasses.fields(circuit)} | {
        name for name, value in vars(type(circuit)).items() if isinstance(value, functools.cached_property)
    }
    assert set(vars(circuit)) <= own


def test_without_a_held_compilation_each_question_reduces_again(reductions):
    circuit = netc.load(RLC)
    netc.compile(circuit)
    netc.transfer_functions(circuit)
    assert len(reductions) == 2


def test_a_held_compilation_is_reused_only_for_its_own_outputs(reductions):
    held = netc.compilation(netc.parse(TWO_OUTPUTS))
    netc.compile(held, outputs=["V(3)", "i(l1)"])  # the same signals, spelled differently
    assert len(reductions) == 1
    model = netc.compile(held, outputs=["i(L1)"])
    assert len(reductions) == 2 and model.outputs == ("i(L1)",) and model.compilation is not held
    # ode picks its row out of the held compilation: v(3) is one of its outputs
    assert netc.ode(held, output="v(3)").q.tolist() == pytest.approx([1, 3, 2])
    assert len(reductions) == 2


def test_a_compilation_is_lazy_and_names_its_signals_before_reducing(reductions):
    held = netc.compilation(netc.parse(TWO_OUTPUTS))
    assert held.outputs == ("v(3)", "i(L1)") and reductions == []
    assert held.states == ("v_C1", "i_L1") and held.inputs == ("V1",) and len(reductions) == 1


def test_the_model_is_lean_and_its_provenance_is_the_compilation():
    model = netc.compile(netc.load(RLC))
    assert isinstance(model, CircuitModel) and isinstance(model, StateSpace)
    held = model.compilation
    assert isinstance(held, Compilation)
    assert model.circuit is held.circuit and model.descriptor is held.descriptor
    assert model.eliminated == held.eliminated == ()
    assert [s.name for s in model.sources] == ["V1"]
    np.testing.assert_array_equal(model.x0, [2.0, 0.0])  # IC=2 on C1
    # C1 = 0.5 F, L1 = 1 H: sqrt(C), sqrt(L)
    np.testing.assert_allclose(model.energy_scales, [np.sqrt(0.5), 1.0])


def test_a_selected_model_keeps_the_sources_and_shift_of_its_inputs():
    # a source across a capacitor loop shifts the state; the model restricted to V2 keeps V2's column
    circuit = netc.parse("loop\nV1 1 0 AC 1\nV2 3 0 AC 1\nR1 1 2 1k\nC1 2 0 1u\nC2 2 3 1u\n.print ac v(2)\n")
    model = netc.compile(circuit)
    part = model.select(inputs=["v2"])
    assert part.inputs == ("V2",) and [s.name for s in part.sources] == ["V2"]
    assert model.input_shift is not None
    np.testing.assert_array_equal(part.input_shift, model.input_shift[:, [1]])
    np.testing.assert_array_equal(part.B, model.B[:, [1]])
    assert part.compilation is model.compilation


# -- named signals ------------------------------------------------------------------


def test_signals_are_found_by_name_in_any_case():
    model = netc.compile(netc.parse(TWO_OUTPUTS))
    assert model.input_index == {"V1": 0} and model.output_index == {"v(3)": 0, "i(L1)": 1}
    assert model.state_index == {"v_C1": 0, "i_L1": 1}
    assert model.find_input("v1") == 0 and model.find_output("I(L1)") == 1 and model.find_state("I_L1") == 1
    assert model.find_input("V2") is None and model.find_output("v(9)") is None


def test_a_missing_signal_is_explained_with_a_did_you_mean_hint():
    model = netc.compile(netc.parse(TWO_OUTPUTS))
    with pytest.raises(CircuitError) as caught:
        model.pick("input", "V11")
    (d,) = caught.value.diagnostics
    assert d.message == "'V11' is not an independent source of the circuit" and d.hint == "did you mean V1?"
    with pytest.raises(CircuitError) as caught:
        model.pick("output", None, option="--output SIG (output=)")
    (d,) = caught.value.diagnostics
    assert d.message == "the circuit has 2 output signals (v(3), i(L1)): choose one"
    assert d.hint == "give --output SIG (output=), e.g. --output v(3)"
    # a circuit without sources has none to choose (it said "has 0 inputs (none): choose one")
    free = netc.compile(netc.parse("free decay\nR1 1 0 1k\nC1 1 0 1u IC=1\n"))
    with pytest.raises(CircuitError) as caught:
        free.pick("input", None, option="--input SRC (input=)")
    (d,) = caught.value.diagnostics
    assert d.message == "the circuit has no independent sources, so there is none to choose" and d.hint is None
    plain = StateSpace([[-1]], [[1]], [[1]], [[0]], states=["x"], inputs=["u"], outputs=["y"])
    with pytest.raises(CircuitError, match="'w' is not an input of the model"):
        plain.pick("input", "w")


def test_transfer_functions_know_their_signals():
    functions = netc.transfer_functions(netc.parse(TWO_OUTPUTS))
    assert isinstance(functions, TransferFunctions) and isinstance(functions, list) and len(functions) == 2
    assert functions.inputs == ("V1",) and functions.outputs == ("v(3)", "i(L1)")
    h = functions.get("v1", "i(l1)")
    assert (h.input, h.output) == ("V1", "i(L1)")
    # I(s) = C s V(s) with V(s) = 2/(s^2 + 3 s + 2): i(L1) = s/(s^2 + 3 s + 2)
    assert h(1j) == pytest.approx(1j / (-1 + 3j + 2), rel=1e-12)
    with pytest.raises(CircuitError, match="did you mean"):
        functions.get("V1", "v(30)")


def test_transfer_functions_of_a_plain_model_are_its_pairs():
    # x' = -x + u1 + 2 u2, y = x: 1/(s + 1) and 2/(s + 1)
    model = StateSpace([[-1]], [[1, 2]], [[1]], [[0, 0]], states=["x"], inputs=["u1", "u2"], outputs=["y"])
    functions = netc.transfer_functions(model)
    assert [(h.input, h.output, round(h.gain, 12)) for h in functions] == [("u1", "y", 1.0), ("u2", "y", 2.0)]
    (h,) = netc.transfer_functions(model, inputs=["U2"])
    assert h.poles.tolist() == [-1.0]
