"""The JFET against ngspice 39 at many bias points (vds < 0 included), its derivatives against finite differences,
its limiting against a scalar reading of jfetload.c, and a Newton solve on its API against ngspice."""

from __future__ import annotations

import numpy as np
import pytest

from netc.compiler.devices import jfet
from netc.compiler.devices.models import resolve_model
from netc.compiler.devices.op_vectors import op_vectors
from tests.devices import newton
from tests.devices.numeric import compare, jacobian_column
from tests.devices.reference import run_points
from tests.devices.test_junction import _fetlim, _pnjlim
from tests.support import ngspice

needs_ngspice = pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")
TIGHT = "reltol=1e-9 vntol=1e-12 abstol=1e-15"

#: name -> (type, model card, instance parameters, temperature [°C]); netc's own values
CARDS = {
    "njf-defaults": ("njf", {}, {}, 27.0),
    "2n5457-like": (
        "njf",
        {"VTO": -1.4, "BETA": 1.1e-3, "LAMBDA": 2.5e-3, "RD": 2, "RS": 2, "CGS": 4e-12, "CGD": 3e-12, "PB": 0.8}
        | {"IS": 1e-14, "B": 0.95, "FC": 0.6},
        {"area": 2.0, "m": 2.0},
        27.0,
    ),
    "pjf-tail": ("pjf", {"VTO": -1.8, "BETA": 1e-3, "LAMBDA": 0.01, "CGS": 2e-12, "CGD": 2e-12, "B": 1.2}, {}, 27.0),
    "hot-xti": ("njf", {"VTO": -2, "BETA": 1e-3, "CGS": 1e-12, "XTI": 3, "EG": 1.1}, {}, 70.0),
    "hot-no-xti": ("njf", {"VTO": -2, "BETA": 1e-3, "CGD": 1e-12, "EG": 1.1}, {}, 70.0),
}


def _card(name):
    kind, model, instance, temp = CARDS[name]
    card = resolve_model(kind, model, temp=temp)
    assert not card.errors
    return card, instance


def _biases(vto: float, n: int, seed: int) -> np.ndarray:
    """(vgs, vds) in n-type terms: a grid, random points, and the region edges of both modes."""
    rng = np.random.default_rng(seed)
    grid = np.array([(g, d) for g in np.linspace(-4, 0.8, 13) for d in np.linspace(-6, 6, 13)])
    random = np.column_stack([rng.uniform(-4, 0.8, n), rng.uniform(-6, 6, n)])
    edges = [(vto, 1.0), (vto + 1e-6, 1.0), (vto + 1, 1.0), (vto + 1, 1.0 + 1e-6), (0.0, 0.0), (-0.5, -1e-9)]
    edges += [(vto + 0.5, -0.5), (-0.0776, 2.0), (0.4, 0.2)]
    return np.concatenate([grid, random, np.array(edges)])


@pytest.mark.ngspice
@needs_ngspice
@pytest.mark.parametrize("name", CARDS)
def test_jfet_vectors_match_ngspice(name, worst):
    kind, model, instance, temp = CARDS[name]
    card, _ = _card(name)
    biases = _biases(card["VT0"], 60, seed=len(name))
    sign = 1.0 if kind == "njf" else -1.0
    points = sign * np.column_stack([biases[:, 1], biases[:, 0], np.zeros(len(biases))])  # d g s
    element = "j{n} {d} {g} {s} jm " + " ".join(f"{k}={v!r}" for k, v in instance.items())
    options = TIGHT + (f" temp={temp!r}" if temp != 27.0 else "")
    models = [f".model jm {kind} " + " ".join(f"{k}={v!r}" for k, v in model.items())]
    vectors = ["vgs", "vgd", "id", "gm", "gds", "ggs", "ggd", "ig", "igd", "qgs", "qgd", "is", "p"]
    ref = run_points(element, ["d", "g", "s"], points, vectors, models=models, options=options)
    j = jfet.build([card] * len(points), **instance)
    t = j.polarity
    controls = np.column_stack([t * ref["vgs"], t * ref["vgd"]])
    ev = jfet.evaluate(j, controls)
    nodes = np.column_stack([points, np.full((len(points), 2), np.nan)])  # the internal nodes: not ngspice's to read
    report = op_vectors("jfet", j, ev, controls, nodes)
    assert (ref["vgs"] < ref["vgd"]).sum() > 50  # vds < 0: the reversed mode is exercised
    for vector in ["id", "ig", "igd"]:
        compare(worst, ("J", name, vector), ev.vectors[vector], ref[vector], rtol=1e-9, atol=1e-15)
    for vector in ["gm", "gds", "ggs", "ggd"]:
        compare(worst, ("J", name, vector), ev.vectors[vector], ref[vector], rtol=1e-6, atol=1e-16)
    for vector in ["is", "p"]:  # only the operating point's report has these (`netc.compiler.devices.op_vectors`)
        compare(worst, ("J", name, vector), report[vector], ref[vector], rtol=1e-9, atol=1e-15)
    # at .op ngspice files the gate capacitances in its charge slots, qgs and qgd
    compare(worst, ("J", name, "cgs"), ev.capacitance[:, 0, jfet.GS], ref["qgs"], rtol=1e-6, atol=1e-21)
    compare(worst, ("J", name, "cgd"), ev.capacitance[:, 1, jfet.GD], ref["qgd"], rtol=1e-6, atol=1e-21)


@pytest.mark.parametrize("name", CARDS)
def test_conductances_and_capacitances_are_the_derivatives(name):
    card, instance = _card(name)
    j = jfet.build([card], **instance)
    rng = np.random.default_rng(5)
    vgs, vds = rng.uniform(-4, 0.8, 3000), rng.uniform(-6, 6, 3000)
    vgd = vgs - vds
    vgst = np.where(vds >= 0, vgs, vgd) - j.vto[0]
    edges = [vgst, vgst - np.abs(vds), vds, vgs + 3 * j.vt[0], vgd + 3 * j.vt[0], vgs - j.depletion[0][0]]
    edges.append(vgd - j.depletion[0][0])
    keep = np.min(np.abs(np.array(edges)), axis=0) > 3e-3
    j = jfet.build([card] * keep.sum(), **instance)
    v = j.polarity[:, None] * np.column_stack([vgs[keep], vgd[keep]])
    ev = jfet.evaluate(j, v)
    current_scale = np.abs(ev.conductance).max(axis=2) + 1e-30
    charge_scale = np.abs(ev.capacitance).max(axis=2) + 1e-36
    for k in range(2):
        current, charge = jacobian_column(lambda x: jfet.evaluate(j, x), v, k, 1e-5)
        np.testing.assert_allclose(ev.conductance[:, :, k] / current_scale, current / current_scale, atol=1e-6)
        np.testing.assert_allclose(ev.capacitance[:, :, k] / charge_scale, charge / charge_scale, atol=1e-6)


def test_b_of_one_is_the_square_law():
    """With B = 1 the channel is SPICE's BETA (vgs - VTO)² (1 + LAMBDA vds) in saturation."""
    card = resolve_model("NJF", {"VTO": -2.0, "BETA": 1e-3, "LAMBDA": 0.01})
    j = jfet.build([card] * 3)
    vgs, vds = np.array([-1.0, -0.5, 0.0]), np.array([5.0, 5.0, 1.0])
    ev = jfet.evaluate(j, np.column_stack([vgs, vgs - vds]))
    square = 1e-3 * (vgs + 2) ** 2 * (1 + 0.01 * vds)
    triode = 1e-3 * vds * (2 * (vgs + 2) - vds) * (1 + 0.01 * vds)
    np.testing.assert_allclose(ev.current[:, 0], np.where(vgs + 2 <= vds, square, triode), rtol=1e-13)


def test_limit_is_jfetloads_rule():
    card = resolve_model("PJF", {"VTO": -1.5})
    n = 3000
    j = jfet.build([card] * n)
    rng = np.random.default_rng(9)
    new, old = rng.uniform(-6, 3, (n, 2)), rng.uniform(-4, 1, (n, 2))
    v, limited = jfet.limit(j, -new, -old)  # a PJF: n-type voltages are the negated ones
    for k in range(n):
        expected, hits = [], []
        for c in range(2):
            x, hit = _pnjlim(new[k, c], old[k, c], j.vt[k], j.vcrit[k])
            expected.append(_fetlim(x, old[k, c], j.vto[k]))
            hits.append(hit)
        np.testing.assert_allclose(-v[k], expected, rtol=1e-14, atol=1e-14)
        assert limited[k] == any(hits)


@pytest.mark.ngspice
@needs_ngspice
@pytest.mark.parametrize("vgate", [-3.0, -0.8, 0.0])
def test_a_newton_solve_on_this_api_reaches_ngspices_operating_point(vgate):
    """A common-source stage, 2.2 kΩ from 9 V with 330 Ω of source degeneration, cut off to fully on."""
    kind, model, instance, _ = CARDS["2n5457-like"]
    j = jfet.build([resolve_model(kind, model)], **instance)
    nodes = jfet.TOPOLOGY.nodes  # d g s #d #s; the gate driven
    resistors = [("d", "#d", j.drain_conductance[0]), ("s", "#s", j.source_conductance[0]), ("s", None, 1 / 330)]
    linear, source = newton.conductance_matrix(nodes, resistors, [("d", 1 / 2200, 9.0), ("g", 1.0, vgate)])
    volts = newton.solve(jfet, j, ["d", "g", "s", "#d", "#s"], linear, source)
    element = "j1 d g s jm " + " ".join(f"{k}={v!r}" for k, v in instance.items())
    deck = ["vdd vdd 0 9", "rl vdd d 2.2k", "rs s 0 330", f"vin in 0 {vgate!r}", "rg in g 1", element]
    deck += [f".model jm {kind} " + " ".join(f"{k}={v!r}" for k, v in model.items()), f".options {TIGHT}"]
    ref = ngspice.run_op("stage\n" + "\n".join(deck) + "\n.end\n", ["v(d)", "v(s)"])
    assert volts[nodes.index("d")] == pytest.approx(ref["v(d)"], rel=1e-8)
    assert volts[nodes.index("s")] == pytest.approx(ref["v(s)"], rel=1e-8, abs=1e-12)


def test_a_mixed_group_evaluates_each_instance_with_its_own_parameters():
    """NJFs and PJFs of different cards, areas and M in one group: each row as that instance alone."""
    names = list(CARDS)
    cards = [_card(name)[0] for name in names]
    area, m = np.array([2.0, 1.0, 0.5, 3.0, 1.5]), np.array([1.0, 2.0, 3.0, 1.0, 2.0])
    group = jfet.build(cards, area=area, m=m)
    rng = np.random.default_rng(11)
    v, old = rng.uniform(-3, 0.7, (len(cards), 2)), rng.uniform(-3, 0.7, (len(cards), 2))
    together, (stepped, limited) = jfet.evaluate(group, v), jfet.limit(group, v, old)
    for k, card in enumerate(cards):
        alone = jfet.build([card], area=area[k], m=m[k])
        single = jfet.evaluate(alone, v[k : k + 1])
        for field in ("current", "conductance", "charge", "capacitance"):
            np.testing.assert_array_equal(getattr(together, field)[k], getattr(single, field)[0], err_msg=field)
        for name, vector in single.vectors.items():
            assert together.vectors[name][k] == vector[0], name
        v_alone, limited_alone = jfet.limit(alone, v[k : k + 1], old[k : k + 1])
        np.testing.assert_array_equal(stepped[k], v_alone[0])
        assert limited[k] == limited_alone[0]
