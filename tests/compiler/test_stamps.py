"""Every stamp alone against its textbook MNA matrices (G x + C x' = b u; Ho, Ruehli & Brennan 1975).

Each circuit below puts one element of interest between nodes 1 and 2 (and
3, 4 for control ports); the expected matrices are written out by hand in
the unknown order of ``netc.compiler.mna.unknowns`` (node voltages, then branch
currents in netlist order).
"""

import numpy as np
import pytest

from netc.compiler.mna.assemble import assemble
from netc.compiler.mna.stamps import STAMPS, stamp_all
from netc.compiler.mna.unknowns import Unknowns
from netc.netlist import elements as el
from netc.netlist.circuit import Circuit
from netc.netlist.kinds import KINDS


def matrices(elements, nodes):
    circuit = Circuit("stamp", tuple(elements), tuple(nodes))
    index = Unknowns(circuit)
    stamp = stamp_all(index)
    n, m = index.size, len(index.sources)
    return (
        assemble(stamp.G, (n, n)).toarray(),
        assemble(stamp.C, (n, n)).toarray(),
        assemble(stamp.b, (n, m)).toarray(),
    )


def test_every_element_kind_has_a_stamp():
    # the linear kinds have a linear stamp; the devices and behavioural sources have their place in the
    # non-linear system (netc.compiler.nonlinear), until the linearization stamps their small-signal models
    from netc.compiler.nonlinear.groups import DEVICE_MODULES

    assert set(STAMPS) == {kind.name for kind in KINDS if not (kind.instance or kind.nonlinear or kind.expanded)}
    assert {kind.name for kind in KINDS if kind.nonlinear} == set(DEVICE_MODULES) | {"bvoltage", "bcurrent"}


def test_resistor_is_a_conductance_between_its_nodes():
    G, C, b = matrices([el.Resistor("R1", "1", "2", 4.0)], ["1", "2"])
    np.testing.assert_array_equal(G, [[0.25, -0.25], [-0.25, 0.25]])
    assert not C.any() and b.shape == (2, 0)


def test_resistor_to_ground_touches_only_its_node():
    G, _, _ = matrices([el.Resistor("R1", "1", "0", 2.0)], ["1"])
    np.testing.assert_array_equal(G, [[0.5]])


def test_capacitor_stamps_the_dynamic_matrix():
    G, C, _ = matrices([el.Capacitor("C1", "1", "2", 3e-6)], ["1", "2"])
    np.testing.assert_array_equal(C, [[3e-6, -3e-6], [-3e-6, 3e-6]])
    assert not G.any()


def test_inductor_has_a_branch_row_minus_voltage_plus_l_di_dt():
    # unknowns v1, v2, i(L1): KCL columns +1/-1; row -(v1 - v2) + L di/dt = 0
    G, C, _ = matrices([el.Inductor("L1", "1", "2", 2e-3)], ["1", "2"])
    np.testing.assert_array_equal(G, [[0, 0, 1], [0, 0, -1], [-1, 1, 0]])
    np.testing.assert_array_equal(C, [[0, 0, 0], [0, 0, 0], [0, 0, 2e-3]])


def test_mutual_inductance_is_k_sqrt_l1_l2_both_ways():
    parts = [
        el.Inductor("L1", "1", "0", 4.0),
        el.Inductor("L2", "2", "0", 9.0),
        el.MutualInductance("K1", "L1", "L2", 0.5),
    ]
    _, C, _ = matrices(parts, ["1", "2"])
    # unknowns v1, v2, i(L1), i(L2); M = 0.5 * sqrt(36) = 3
    np.testing.assert_array_equal(C[2:, 2:], [[4.0, 3.0], [3.0, 9.0]])


def test_voltage_source_row_is_v_plus_minus_v_minus_equals_u():
    G, _, b = matrices([el.VoltageSource("V1", "1", "2", dc=5.0)], ["1", "2"])
    np.testing.assert_array_equal(G, [[0, 0, 1], [0, 0, -1], [1, -1, 0]])
    np.testing.assert_array_equal(b, [[0], [0], [1]])


def test_current_source_pushes_u_out_of_its_first_node():
    # "I1 a b" pushes current from a through itself to b: it leaves node a
    G, _, b = matrices([el.CurrentSource("I1", "1", "2", dc=1.0)], ["1", "2"])
    np.testing.assert_array_equal(b, [[-1], [1]])
    assert not G.any()


def test_vcvs_row_is_output_minus_gain_times_control():
    parts = [el.VCVS("E1", "1", "2", "3", "4", 10.0)]
    G, _, _ = matrices(parts, ["1", "2", "3", "4"])
    # unknowns v1..v4, i(E1)
    expected = np.zeros((5, 5))
    expected[0, 4], expected[1, 4] = 1, -1
    expected[4, :4] = [1, -1, -10, 10]
    np.testing.assert_array_equal(G, expected)


def test_vccs_injects_gm_times_control_out_of_its_first_node():
    G, _, _ = matrices([el.VCCS("G1", "1", "2", "3", "4", 0.01)], ["1", "2", "3", "4"])
    expected = np.zeros((4, 4))
    expected[0, 2:] = [0.01, -0.01]
    expected[1, 2:] = [-0.01, 0.01]
    np.testing.assert_array_equal(G, expected)


def test_cccs_is_gain_times_the_control_branch_current():
    parts = [el.VoltageSource("V1", "3", "0"), el.CCCS("F1", "1", "2", "V1", 5.0)]
    G, _, _ = matrices(parts, ["1", "2", "3"])
    # unknowns v1, v2, v3, i(V1)
    np.testing.assert_array_equal(G[:2, 3], [5.0, -5.0])


def test_ccvs_row_is_output_minus_r_times_control_current():
    parts = [el.VoltageSource("V1", "3", "0"), el.CCVS("H1", "1", "2", "V1", 100.0)]
    G, _, _ = matrices(parts, ["1", "2", "3"])
    # unknowns v1, v2, v3, i(V1), i(H1)
    np.testing.assert_array_equal(G[4], [1, -1, 0, -100, 0])
    np.testing.assert_array_equal(G[:2, 4], [1, -1])


def test_ideal_opamp_is_a_nullor():
    # output current is an unknown; its row forces v(in+) = v(in-)
    G, _, _ = matrices([el.OpAmp("E1", "1", "0", "2", "3")], ["1", "2", "3"])
    np.testing.assert_array_equal(G[3], [0, 1, -1, 0])
    np.testing.assert_array_equal(G[:3, 3], [1, 0, 0])


def test_finite_gain_opamp_is_a_vcvs():
    G, _, _ = matrices([el.OpAmp("E1", "1", "0", "2", "3", gain=1e5)], ["1", "2", "3"])
    np.testing.assert_array_equal(G[3], [1, -1e5, 1e5, 0])


@pytest.mark.parametrize("value", [1.0, 1e-12, 1e9])
def test_stamps_sum_where_elements_share_nodes(value):
    parts = [el.Resistor("R1", "1", "0", value), el.Resistor("R2", "1", "0", value)]
    G, _, _ = matrices(parts, ["1"])
    np.testing.assert_allclose(G, [[2 / value]], rtol=1e-15)
