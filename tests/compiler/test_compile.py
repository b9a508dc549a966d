"""compile_model: states, names, eliminations, initial states and the errors a user can act on.

Expected matrices are derived by hand in the comments beside them.
"""

import numpy as np
import pytest

import netc
from netc.netlist.diagnostics import CircuitError

SERIES_RLC = """series RLC
V1 1 0 DC 1
R1 1 2 3
L1 2 3 1
C1 3 0 0.5 IC=2
.probe v(3)
"""


def test_series_rlc_states_follow_netlist_order_and_textbook_matrices():
    # L di/dt = u - R i - v ; C dv/dt = i  (R = 3, L = 1, C = 0.5)
    model = netc.compile(netc.parse(SERIES_RLC))
    assert model.states == ("i_L1", "v_C1")
    np.testing.assert_allclose(model.A, [[-3, -1], [2, 0]], atol=1e-12)
    np.testing.assert_allclose(model.B, [[1], [0]], atol=1e-12)
    np.testing.assert_allclose(model.C, [[0, 1]], atol=1e-12)
    np.testing.assert_allclose(model.x0, [0, 2])
    assert model.definitions == ("i_L1 = i(L1), from 2 to 3", "v_C1 = v(3)")


def test_outputs_default_to_probe_then_every_node():
    assert netc.compile(netc.parse(SERIES_RLC)).outputs == ("v(3)",)
    text = SERIES_RLC.replace(".probe v(3)\n", "")
    assert netc.compile(netc.parse(text)).outputs == ("v(1)", "v(2)", "v(3)")


def test_output_names_take_the_circuit_spelling_and_drop_duplicates():
    model = netc.compile(netc.parse(SERIES_RLC), outputs=["V(3)", "v(3,0)", "i(l1)"])
    assert model.outputs == ("v(3)", "i(L1)")


def test_unknown_output_node_is_an_error_that_suggests_the_right_name():
    with pytest.raises(CircuitError) as caught:
        netc.compile(netc.parse(SERIES_RLC), outputs=["v(33)"])
    assert "no node '33'" in str(caught.value) and "did you mean" in str(caught.value)


def test_capacitor_across_a_source_is_eliminated_with_its_loop():
    model = netc.compile(netc.parse("cap across source\nV1 1 0 1\nC1 1 0 1u\nR1 1 2 1k\nC2 2 0 1u\n"), outputs=["v(2)"])
    assert model.states == ("v_C2",)
    assert [(e.element, e.reason) for e in model.eliminated] == [("C1", "in a loop with V1")]
    np.testing.assert_allclose(model.A, [[-1000.0]])


def test_current_of_a_capacitor_across_a_source_is_rejected_with_what_works():
    circuit = netc.parse("cap across source\nV1 1 0 1\nC1 1 0 1u\n")
    with pytest.raises(CircuitError) as caught:
        netc.compile(circuit, outputs=["i(C1)"])
    message = str(caught.value)
    assert "i(C1) depends on dV1/dt" in message and "netc tf" in message
    (h,) = netc.transfer_functions(circuit, outputs=["i(C1)"])
    np.testing.assert_allclose(h.num, [1e-6, 0.0], atol=1e-20)  # H = sC
    np.testing.assert_allclose(h.den, [1.0])


def test_capacitive_divider_shifts_the_state_to_remove_the_input_derivative():
    # C1 (1 F) from 1 to 2, C2 (3 F) from 2 to 0: v_C1' = C2/(C1+C2) V1' = 0.75 V1'
    model = netc.compile(netc.parse("divider\nV1 1 0 1\nC1 1 2 1\nC2 2 0 3\n"), outputs=["v(2)"])
    assert model.states == ("v_C1",)
    np.testing.assert_allclose(model.input_shift, [[0.75]])
    np.testing.assert_allclose(model.A, [[0.0]], atol=1e-15)
    np.testing.assert_allclose(model.B, [[0.0]], atol=1e-15)
    np.testing.assert_allclose(model.C, [[-1.0]])  # v(2) = V1 - v_C1 = -x~ + 0.25 V1
    np.testing.assert_allclose(model.D, [[0.25]])
    assert any("shifted" in note for note in model.notes)


def test_series_inductors_keep_the_first():
    model = netc.compile(netc.parse("series L\nV1 1 0 1\nR1 1 2 2\nL1 2 3 1\nL2 3 0 3\n"), outputs=["v(3)"])
    assert model.states == ("i_L1",)
    assert model.eliminated[0].element == "L2" and "cutset with L1" in model.eliminated[0].reason
    np.testing.assert_allclose(model.A, [[-0.5]])  # i' = (V1 - 2 i)/(L1 + L2)


def test_perfect_coupling_lowers_the_order_and_says_why():
    text = "k=1\nV1 1 0 1\nR1 1 2 1\nL1 2 0 1\nL2 3 0 4\nR2 3 0 1\nK1 L1 L2 1\n"
    model = netc.compile(netc.parse(text), outputs=["v(3)"])
    assert model.states == ("i_L1",)
    assert "perfectly coupled" in model.eliminated[0].reason and "K1" in model.eliminated[0].reason


def test_contradicting_initial_conditions_are_projected_by_charge_conservation():
    text = "parallel\nR1 1 0 1k\nC1 1 0 1u IC=1\nC2 1 0 3u IC=2\n"
    model = netc.compile(netc.parse(text))
    np.testing.assert_allclose(model.x0, [(1e-6 * 1 + 3e-6 * 2) / 4e-6])
    assert any("charge" in d.message for d in model.diagnostics)


def test_node_initial_conditions_set_capacitor_states():
    model = netc.compile(netc.parse("ic\nR1 1 2 1k\nC1 1 2 1u\nR2 2 0 1k\n.ic v(1)=3 v(2)=1\n"))
    np.testing.assert_allclose(model.x0, [2.0])


def test_a_circuit_without_dynamics_is_a_pure_gain():
    model = netc.compile(netc.parse("divider\nV1 1 0 1\nR1 1 2 1k\nR2 2 0 3k\n"), outputs=["v(2)"])
    assert model.A.shape == (0, 0) and model.B.shape == (0, 1) and model.C.shape == (1, 0)
    np.testing.assert_allclose(model.D, [[0.75]])


def test_zero_resistance_is_an_error_at_the_card():
    with pytest.raises(CircuitError) as caught:
        netc.compile(netc.parse("short\nV1 1 0 1\nR1 1 0 0\n"))
    assert "R1 has zero resistance" in str(caught.value) and ":3:" in str(caught.value)


def test_sparse_and_dense_reductions_agree_on_a_ladder():
    from netc.compiler import compile_model

    lines = ["ladder", "V1 n0 0 AC 1"]
    for k in range(1, 41):
        lines += [f"R{k} n{k - 1} m{k} 1k", f"L{k} m{k} n{k} 1m", f"C{k} n{k} 0 1n"]
    circuit = netc.parse("\n".join(lines))
    dense = compile_model(circuit, outputs=["v(n40)"], method="dense")
    sparse = compile_model(circuit, outputs=["v(n40)"], method="sparse")
    assert dense.states == sparse.states
    for a, b in zip(dense.dense(), sparse.dense()):
        np.testing.assert_allclose(a, b, atol=1e-9 * np.abs(a).max())


def test_huge_models_stay_sparse():
    import scipy.sparse as sp

    lines = ["rc ladder", "V1 n0 0 AC 1"]
    for k in range(1, 1501):
        lines += [f"R{k} n{k - 1} n{k} 1k", f"C{k} n{k} 0 1n"]
    model = netc.compile(netc.parse("\n".join(lines)), outputs=["v(n1500)"])
    assert sp.issparse(model.A) and model.A.nnz == 3 * 1500 - 2
