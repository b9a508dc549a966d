"""Each kind's small-signal stamp in ngspice's terms (`netc.compiler.devices.stamps`): the same node matrix as
its exact Jacobian at bias points of every region (reversed FETs, saturated BJTs included), and the entries
ngspice loads (gm alone at a JFET's gate, -gds alone across a reversed MOSFET) exact where the Jacobian's
controls make them a difference of larger numbers."""

from __future__ import annotations

import numpy as np
import pytest

from netc.compiler.devices import bjt, diode, jfet, mos1, node_matrix
from netc.compiler.devices.models import resolve_model
from netc.compiler.devices.stamps import small_signal_terms
from tests.devices import test_bjt, test_diode, test_jfet, test_mos1


def _stamp(topology, terms) -> np.ndarray:
    """The (N, n, n) node matrix of ``terms``, each entry the sum of the terms at it, in their order."""
    index = topology.nodes.index
    n = len(terms[0].value)
    matrix = np.zeros((n, len(topology.nodes), len(topology.nodes)))
    for term in terms:
        for row, row_sign in ((term.branch.plus, 1.0), (term.branch.minus, -1.0)):
            for column, column_sign in ((term.control.plus, 1.0), (term.control.minus, -1.0)):
                matrix[:, index(row), index(column)] += row_sign * column_sign * term.value
    return matrix


def _evaluations():
    """(kind, module, evaluation) of each card of the device tests at random controls over every region."""
    rng = np.random.default_rng(16)
    n = 400
    for name, (model, instance, temp) in test_diode.CARDS.items():
        d = diode.build([resolve_model("d", model, temp=temp)] * n, **instance)
        yield f"diode {name}", "diode", diode.TOPOLOGY, diode.evaluate(d, rng.uniform(-5, 0.9, (n, 1)))
    for name, (kind, model, instance, temp) in test_jfet.CARDS.items():
        j = jfet.build([resolve_model(kind, model, temp=temp)] * n, **instance)
        v = j.polarity[:, None] * rng.uniform(-4, 0.8, (n, 2))
        yield f"jfet {name}", "jfet", jfet.TOPOLOGY, jfet.evaluate(j, v)
    for name, (kind, model, instance, temp) in test_mos1.CARDS.items():
        m = mos1.build([resolve_model(kind, model, temp=temp)] * n, **instance)
        gs, ds, bs = rng.uniform(-2, 5, n), rng.uniform(-5, 5, n), rng.uniform(-3, 0.8, n)
        yield (
            f"mos1 {name}",
            "mosfet",
            mos1.TOPOLOGY,
            mos1.evaluate(m, m.polarity[:, None] * np.column_stack([gs, ds, bs])),
        )
    for name, (kind, model, instance, temp) in test_bjt.CARDS.items():
        q = bjt.build([resolve_model(kind, model, temp=temp)] * n, **instance)
        v = rng.uniform(-3, 0.9, (n, 6))
        v[:, 3] = rng.uniform(-0.1, 0.1, n)  # bb: the base resistance's drop
        yield (
            f"bjt {name}",
            "bjt",
            bjt.TOPOLOGY,
            bjt.evaluate(q, q.polarity[:, None] * v * [1, 1, 1, 0, 1, 1] + v * [0, 0, 0, 1, 0, 0]),
        )


@pytest.mark.parametrize(
    ("name", "kind", "topology", "evaluation"), list(_evaluations()), ids=lambda x: x if isinstance(x, str) else ""
)
def test_the_stamp_is_the_small_signal_jacobian(name, kind, topology, evaluation):
    ours = _stamp(topology, small_signal_terms(kind, evaluation))
    theirs = node_matrix(topology, evaluation.small_signal)
    scale = np.abs(theirs).max(axis=(1, 2))[:, None, None] + 1e-300
    assert np.max(np.abs(ours - theirs) / scale) <= 1e-14


def test_a_jfet_at_vds_near_zero_stamps_gm_itself_at_the_gate():
    # the random profile's seed 3231541948: drain and source on one node through RD, RS, v_ds of some 1e-12 V,
    # so gm of 1e-15 S beside gds of 2e-3 S; (gm + gds) - gds was gm off by some 1e-19 S, beside 1e-12 S of gmin
    j = jfet.build([resolve_model("njf", {"VTO": -2, "BETA": 1e-3}, temp=27.0)])
    ev = jfet.evaluate(j, np.array([[-0.8, -0.8 - 3e-12]]))
    gm, gds, ggd = ev.vectors["gm"][0], ev.vectors["gds"][0], ev.vectors["ggd"][0]
    assert 0 < gm < 1e-14 < 1e-3 < gds
    node = jfet.TOPOLOGY.nodes.index
    matrix = _stamp(jfet.TOPOLOGY, small_signal_terms("jfet", ev))[0]
    assert matrix[node("#d"), node("g")] == gm - ggd  # one rounding, as jfetload.c's (gm - ggd)
    assert matrix[node("#d"), node("#d")] == gds + ggd


def test_a_reversed_mosfet_stamps_gds_itself_across_the_channel():
    # reversed (v_ds < 0, ngspice's mode -1) and saturated, with a gds 1e-7 of gm: from the controls (v_gs, v_ds,
    # v_bs) the entry at (#d, #s) was -(gm + gds + gmbs) + gm + gmbs, gds off by some 1e-20 S
    card = resolve_model("nmos", {"VTO": 0.5, "KP": 1e-4, "LAMBDA": 1e-6, "GAMMA": 0.5}, temp=27.0)
    m = mos1.build([card], width=1e-5, length=1e-6)
    ev = mos1.evaluate(m, np.array([[1.2 - 4.79, -4.79, -1.0 - 4.79]]))  # v_gd = 1.2, v_bd = -1
    gm, gds, gmbs = ev.vectors["gm"][0], ev.vectors["gds"][0], ev.vectors["gmbs"][0]
    assert ev.vectors["vds"][0] < 0 and gds < 1e-6 * gm and gmbs > 0
    node = mos1.TOPOLOGY.nodes.index
    matrix = _stamp(mos1.TOPOLOGY, small_signal_terms("mosfet", ev))[0]
    assert matrix[node("#d"), node("#s")] == -gds  # mos1load.c's -(gds + xnrm (gm + gmbs)), xnrm = 0
    assert matrix[node("#s"), node("g")] == gm and matrix[node("#s"), node("b")] == gmbs - ev.vectors["gbs"][0]
