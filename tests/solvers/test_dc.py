"""DC operating point on hand-stamped descriptors: values, SPICE signs, and the floating-node error."""

import pytest

from netc.netlist.diagnostics import CircuitError
from netc.netlist.waveforms import Pulse, Sine
from netc.solvers import operating_point
from tests.solvers.handmade import Network


def test_divider_with_an_inductor_short_and_spice_current_sign():
    # V1 = 10 V into 1k, then 1k || (L short + 1k): v(2) = 10 * 500 / 1500; i(V1) flows + -> - inside: negative
    net = Network().V("V1", "1", "0", 10).R("1", "2", 1e3).R("2", "0", 1e3).L("L1", "2", "3", 1e-3).R("3", "0", 1e3)
    op = operating_point(net.descriptor(["v(2)", "v(3)", "i(V1)", "i(L1)"]))
    assert op["v(2)"] == pytest.approx(10 / 3)
    assert op["v(3)"] == pytest.approx(10 / 3)
    assert op["i(V1)"] == pytest.approx(-10 / 1500)
    assert op["i(L1)"] == pytest.approx(10 / 3 / 1e3)


def test_capacitor_is_open_and_current_source_pushes_into_its_second_node():
    # I1 0 1 1m pushes 1 mA from ground through itself into node 1: v(1) = +1 V across 1k
    net = Network().I("I1", "0", "1", 1e-3).R("1", "0", 1e3).C("1", "0", 1e-6)
    assert operating_point(net.descriptor(["v(1)"]))["v(1)"] == pytest.approx(1.0)


def test_vcvs_gain_and_vccs_sign():
    # E1 3 0 2 0 10 ; G1 0 4 2 0 1m pushes 1 mS * v(2) from ground into node 4 through 1k
    net = (
        Network()
        .V("V1", "2", "0", 0.5)
        .E("E1", "3", "0", "2", "0", 10)
        .R("3", "0", 1e3)
        .G("0", "4", "2", "0", 1e-3)
        .R("4", "0", 1e3)
    )
    op = operating_point(net.descriptor(["v(3)", "v(4)"]))
    assert op["v(3)"] == pytest.approx(5.0)
    assert op["v(4)"] == pytest.approx(0.5)


def test_a_source_without_dc_value_uses_its_waveform_at_t0_like_ngspice():
    # ngspice .op: V1 1 0 PULSE(1 2 1m) -> v(1) = 1; SIN(0.5 1 1k 0 0 90) -> 1.5
    net = Network().V("V1", "1", "0", waveform=Pulse(1, 2, 1e-3)).R("1", "0", 1e3)
    assert operating_point(net.descriptor(["v(1)"]))["v(1)"] == pytest.approx(1.0)
    net = Network().V("V1", "1", "0", waveform=Sine(0.5, 1, 1e3, 0, 0, 90)).R("1", "0", 1e3)
    assert operating_point(net.descriptor(["v(1)"]))["v(1)"] == pytest.approx(1.5)
    net = Network().V("V1", "1", "0", 5, waveform=Pulse(1, 2)).R("1", "0", 1e3)
    assert operating_point(net.descriptor(["v(1)"]))["v(1)"] == pytest.approx(5.0)


def test_nodes_behind_a_capacitor_are_named_with_a_leak_resistor_hint():
    net = Network().V("V1", "1", "0", 10).R("1", "2", 1e3).C("2", "3", 1e-6).R("3", "4", 1e3).C("4", "0", 1e-9)
    with pytest.raises(CircuitError) as caught:
        operating_point(net.descriptor(["v(2)"]))
    (diagnostic,) = caught.value.diagnostics
    assert "nodes 3, 4" in diagnostic.message and "no DC path to ground" in diagnostic.message
    assert "R_leak 3 0 1G" in diagnostic.hint


def test_two_floating_islands_are_two_diagnostics():
    net = Network().V("V1", "1", "0", 1).C("1", "a", 1e-6).R("a", "0", 1).C("1", "x", 1e-6).C("x", "y", 1e-6)
    net.C("y", "0", 1e-6).C("1", "z", 1e-6).C("z", "0", 1e-6)
    with pytest.raises(CircuitError) as caught:
        operating_point(net.descriptor(["v(1)"]))
    messages = [d.message for d in caught.value.diagnostics]
    assert len(messages) == 3  # x, y and z are each isolated at DC
    assert any("node x has" in m for m in messages)


def test_an_inductor_loop_with_a_voltage_source_names_the_currents():
    net = Network().V("V1", "1", "0", 1).L("L1", "1", "0", 1e-3).R("1", "0", 5)
    with pytest.raises(CircuitError) as caught:
        operating_point(net.descriptor(["v(1)"]))
    assert "V1, L1" in caught.value.diagnostics[0].message
