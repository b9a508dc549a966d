"""An RF port's internal node, ngspice's ``V1#res``: the source sits between it and n-, z0 between n+ and it.

ngspice 39 builds a ``portnum`` source as an ideal source from ``V1#res`` to n- behind its z0 from n+,
and lists ``v(v1#res)`` among the node voltages. netc's port row holds the same relation without the
node, so v(V1#res) = v(n-) + the source's value is a signal of every analysis and of the model. The
deck (this project's): V1 (z0 = 50) from node a to node m, m held at 0.5 V by V3, R1 = 100 from a to b,
V2 (z0 = 75) from b to ground, C1 at b; at DC the current (0.5 + 1 - 0.25) / 225 runs from V1#res to V2#res.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import netc
from tests.support import ngspice

DECK = """ports
V1 a m dc 1 ac 1 portnum 1 z0 50
V3 m 0 dc 0.5
R1 a b 100
V2 b 0 dc 0.25 ac 0 portnum 2 z0 75
C1 b 0 1n
.print ac v(V1#res) v(v2#RES, b)
.end
"""
SIGNALS = ["v(a)", "v(b)", "v(V1#res)", "v(V2#res)", "v(a,V1#res)", "i(V1)", "i(V2)"]


def parse():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", netc.NetcWarning)
        return netc.parse(DECK)


def test_the_internal_node_is_the_source_value_above_n_minus_in_the_operating_point():
    op = netc.operating_point(parse())
    current = (0.5 + 1 - 0.25) / (50 + 100 + 75)  # out of V1's + terminal, through z0, R1 and V2's z0
    assert op["v(V1#res)"] == pytest.approx(1.5, rel=1e-14) and op["v(V2#res)"] == pytest.approx(0.25, rel=1e-14)
    assert op["v(a)"] == pytest.approx(1.5 - 50 * current, rel=1e-14)
    assert op["i(V1)"] == pytest.approx(-current, rel=1e-14)


def test_the_print_card_names_it_in_any_case_and_the_model_answers_it():
    ckt = parse()
    assert [str(s) for s in ckt.outputs] == ["v(V1#res)", "v(V2#res,b)"]
    model = netc.compile(ckt)
    assert model.outputs == ("v(V1#res)", "v(V2#res,b)")
    dc_gain = np.asarray(model.D - model.C @ np.linalg.solve(model.A, model.B))
    op = netc.operating_point(ckt)
    u = np.array([1.0, 0.5, 0.25])  # V1, V3, V2 in netlist order
    assert list(model.inputs) == ["V1", "V3", "V2"]
    assert dc_gain @ u == pytest.approx([op["v(V1#res)"], op["v(V2#res)"] - op["v(b)"]], rel=1e-12)


def test_a_name_that_is_not_a_port_is_still_an_unknown_node():
    with pytest.raises(netc.NetcError, match="there is no node 'V3#res'"):
        netc.ac(parse(), [1e3], outputs=["v(V3#res)"])


@pytest.mark.ngspice
@pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")
def test_op_ac_and_the_model_agree_with_ngspice_at_the_internal_node():
    ckt = parse()
    reference = ngspice.run_op(DECK, SIGNALS)
    op = netc.operating_point(ckt)
    op["v(a,V1#res)"] = op["v(a)"] - op["v(V1#res)"]  # every signal but this difference is the op's own
    for signal in SIGNALS:
        assert op[signal] == pytest.approx(reference[signal], rel=1e-12, abs=1e-15), signal
    freqs, theirs = ngspice.run_ac(DECK, SIGNALS, ("dec", 3, 1e5, 1e8))
    _, ours = netc.ac(ckt, freqs, outputs=SIGNALS)
    model = netc.compile(ckt, outputs=SIGNALS)
    A, B, C, D = (np.asarray(m) for m in (model.A, model.B, model.C, model.D))
    u = np.array([1.0, 0.0, 0.0])  # the AC values of V1, V3, V2
    for k, f in enumerate(freqs):
        through_model = (C @ np.linalg.solve(2j * np.pi * f * np.eye(A.shape[0]) - A, B) + D) @ u
        for row, signal in enumerate(SIGNALS):
            assert ours[signal][k] == pytest.approx(theirs[signal][k], rel=1e-10, abs=1e-15), (signal, f)
            assert through_model[row] == pytest.approx(theirs[signal][k], rel=1e-10, abs=1e-15), (signal, f)
