"""The Gummel-Poon BJT against ngspice 39 at many bias points, its derivatives against finite differences,
and a Newton solve built on its API against ngspice's operating point."""

from __future__ import annotations

import numpy as np
import pytest

from netc.compiler.devices import bjt, gummel_poon
from netc.compiler.devices.evaluation import node_matrix
from netc.compiler.devices.models import resolve_model
from netc.compiler.devices.op_vectors import op_vectors
from tests.devices import newton
from tests.devices.numeric import compare, jacobian_column
from tests.devices.reference import run_points
from tests.support import ngspice

needs_ngspice = pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")
TIGHT = "reltol=1e-9 vntol=1e-12 abstol=1e-15"

#: name -> (type, model card, instance parameters, temperature [°C]); netc's own values, resembling the parts named
CARDS = {
    "npn-defaults": ("npn", {}, {}, 27.0),
    "2n2222-like": (
        "npn",
        {
            **{"IS": 1.8e-14, "BF": 200, "VAF": 80, "IKF": 0.3, "ISE": 5e-14, "NE": 1.6, "BR": 4, "VAR": 20},
            **{"IKR": 0.05, "ISC": 1e-13, "NC": 2, "RB": 10, "IRB": 1e-4, "RBM": 2, "RE": 0.3, "RC": 1.2},
            **{"CJE": 25e-12, "VJE": 0.7, "MJE": 0.35, "TF": 0.4e-9, "XTF": 3, "VTF": 2, "ITF": 0.4},
            **{"CJC": 8e-12, "VJC": 0.6, "MJC": 0.3, "XCJC": 0.6, "TR": 40e-9, "CJS": 2e-12, "VJS": 0.6, "MJS": 0.4},
        },
        {},
        27.0,
    ),
    "2n3906-like": (
        "pnp",
        {
            **{"IS": 1e-14, "BF": 180, "VAF": 30, "IKF": 0.1, "ISE": 2e-14, "CJE": 10e-12, "CJC": 6e-12},
            **{"TF": 0.5e-9, "CJS": 3e-12, "ISS": 1e-16, "RB": 5, "NKF": 0.6, "MJS": 0.3},
        },
        {},
        27.0,
    ),
    "vertical-pnp": ("pnp", {"SUBS": 1, "CJS": 1e-12, "ISS": 1e-17, "CJC": 1e-12, "XCJC": 0.7, "RB": 50}, {}, 27.0),
    "scaled": (
        "npn",
        {"IS": 1e-16, "ISS": 1e-17, "CJS": 1e-12, "IBE": 2e-16, "IBC": 3e-16, "RB": 20, "RBM": 5, "CJC": 1e-12},
        {"area": 2.0, "areab": 3.0, "areac": 1.5, "m": 3.0},
        27.0,
    ),
    "area-squared": ("npn", {"IS": 1e-16, "CJC": 1e-12, "XCJC": 0.5, "RB": 20, "ISC": 1e-15}, {"area": 2.0}, 27.0),
    "hot": (
        "npn",
        {"IS": 1e-16, "CJE": 1e-12, "TF": 1e-9, "XTB": 1.5, "XTI": 3.5, "ISE": 1e-14, "ISC": 2e-3, "CJC": 1e-12},
        {},
        75.0,
    ),
}


def _junctions(polarity: int, lateral: bool, n: int, seed: int) -> np.ndarray:
    """Junction voltages (vbe, vbc, vsub) in n-type terms: a grid over the regions, random points, the edges."""
    rng = np.random.default_rng(seed)
    grid = np.array([(be, bc) for be in np.linspace(-3, 0.9, 12) for bc in np.linspace(-8, 0.8, 10)])
    edges = np.array([(0.0, -1.0), (1e-9, -1.0), (-0.0776, -2), (0.35, -0.1036), (0.45, 0.3), (-0.5, 0.75)])
    random = np.column_stack([rng.uniform(-3, 0.9, n), rng.uniform(-8, 0.8, n)])
    pairs = np.concatenate([grid, random, edges])
    vsub = rng.uniform(-6, 0.75, len(pairs))
    return np.column_stack([pairs, vsub])


def _terminals(kind: str, junctions: np.ndarray, lateral: bool) -> np.ndarray:
    sign = 1.0 if kind == "npn" else -1.0
    vbe, vbc, vsub = junctions.T
    b, c = vbe, vbe - vbc
    s = np.where(lateral, b, c) + vsub
    return sign * np.column_stack([c, b, np.zeros_like(b), s])


def _card(name):
    kind, model, instance, temp = CARDS[name]
    card = resolve_model(kind, model, temp=temp)
    assert not card.errors
    return card, instance


VECTORS = ["vbe", "vbc", "ic", "ib", "ie", "gm", "gpi", "gmu", "go", "gx", "cpi", "cmu", "cbx", "csub", "cexbc"]
CHARGES = ["qbe", "qbc", "qbx", "qsub"]
#: the vectors only the operating point's report has (`netc.compiler.devices.op_vectors`)
REPORT = ["gdsub", "p"]


@pytest.mark.ngspice
@needs_ngspice
@pytest.mark.parametrize("name", CARDS)
def test_bjt_vectors_match_ngspice(name, worst):
    kind, model, instance, temp = CARDS[name]
    card, _ = _card(name)
    lateral = card["SUBS"] == -1
    points = _terminals(kind, _junctions(card.polarity, lateral, 60, seed=len(name)), lateral)
    element = "q{n} {c} {b} {e} {s} qm " + " ".join(f"{k}={v!r}" for k, v in instance.items())
    options = TIGHT + (f" temp={temp!r}" if temp != 27.0 else "")
    models = [f".model qm {kind} " + " ".join(f"{k}={v!r}" for k, v in model.items())]
    ref = run_points(element, ["c", "b", "e", "s"], points, VECTORS + CHARGES + REPORT, models=models, options=options)
    q = bjt.build([card] * len(points), **instance)
    controls = _controls(q, points, ref)
    ev = bjt.evaluate(q, controls)
    nodes = np.column_stack([points, np.full((len(points), 3), np.nan)])  # the internal nodes: not ngspice's to read
    report = op_vectors("bjt", q, ev, controls, nodes)
    for vector in ["ic", "ib", "ie"]:
        compare(worst, ("Q", name, vector), ev.vectors[vector], ref[vector], rtol=1e-9, atol=1e-15)
    for vector in ["gm", "gpi", "gmu", "go", "gx"]:
        compare(worst, ("Q", name, vector), ev.vectors[vector], ref[vector], rtol=1e-6, atol=1e-16)
    for vector in ["cpi", "cmu", "cbx", "csub", "cexbc"]:
        compare(worst, ("Q", name, vector), ev.vectors[vector], ref[vector], rtol=1e-6, atol=1e-21)
    for vector in CHARGES:
        compare(worst, ("Q", name, vector), ev.vectors[vector], ref[vector], rtol=1e-6, atol=1e-24)
    compare(worst, ("Q", name, "gdsub"), report["gdsub"], ref["gdsub"], rtol=1e-6, atol=1e-16)
    compare(worst, ("Q", name, "p"), report["p"], ref["p"], rtol=1e-9, atol=1e-15)


def _controls(q: bjt.Bjts, points: np.ndarray, ref: dict) -> np.ndarray:
    """netc's control voltages at ngspice's state: its own vbe, vbc; the internal base from the current in RB."""
    t = q.polarity
    c, b, e, s = points.T
    # the current in RB is ib, except that ngspice's ib of a lateral device carries the substrate current
    # with the n-type sign: there, i(RB) = t (cb + cdsub) with t cb = -(ie + ic)
    through_rb = np.where(q.lateral, -2 * (ref["ie"] + ref["ic"]) - ref["ib"], ref["ib"])
    gx = np.where(ref["gx"] != 0, ref["gx"], 1.0)
    base = np.where(q.rb != 0, b - through_rb / gx, b)
    collector = base - t * ref["vbc"]
    return np.column_stack([t * ref["vbe"], t * ref["vbc"], b - collector, b - base, collector - s, base - s])


def _points_inside(q: bjt.Bjts, n: int, seed: int) -> np.ndarray:
    """Random control voltages away from the region edges, where one-sided slopes differ."""
    rng = np.random.default_rng(seed)
    t = q.polarity[:n]
    v = np.column_stack(
        [rng.uniform(-3, 0.85, n), rng.uniform(-6, 0.75, n), rng.uniform(-6, 0.75, n), rng.uniform(-0.1, 0.1, n)]
    )
    vsub = rng.uniform(-5, 0.7, n)
    edges_be = np.array([0.0, -3 * q.vt[0] * q.nf[0], -3 * q.vt[0] * q.ne[0], q.be_depletion[0][0]])
    edges_bc = np.array([-3 * q.vt[0] * q.nr[0], -3 * q.vt[0] * q.nc[0], q.bc_depletion[0][0]])
    far = lambda x, edges: np.min(np.abs(x[:, None] - edges[None, :]), axis=1) > 3e-3
    keep = far(v[:, 0], edges_be) & far(v[:, 1], edges_bc) & far(v[:, 2], edges_bc) & far(vsub, np.array([0.0]))
    ttype = np.where(q.lateral[:n], -1.0, 1.0) * t
    controls = np.column_stack([t * v[:, 0], t * v[:, 1], t * v[:, 2], v[:, 3], -ttype * vsub, -ttype * vsub])
    if (q.irb != 0).any():  # ngspice's IRB formula loses digits at small cb/IRB: compare where it keeps them
        base_current = bjt.evaluate(q, controls, gmin=0.0).current[:, 1] * t / q.m  # the be branch carries t m cb
        keep &= base_current / q.irb > 1e-4
    return controls[keep]


@pytest.mark.parametrize("name", CARDS)
def test_conductances_and_capacitances_are_the_derivatives(name):
    card, instance = _card(name)
    v = _points_inside(bjt.build([card] * 1000, **instance), 1000, seed=7)
    q = bjt.build([card] * len(v), **instance)
    ev = bjt.evaluate(q, v)
    # relative to each row's largest entry: each point and branch on its own scale
    current_scale = np.abs(ev.conductance).max(axis=2) + 1e-30
    charge_scale = np.abs(ev.capacitance).max(axis=2) + 1e-36
    for k in range(6):
        current, charge = jacobian_column(lambda x: bjt.evaluate(q, x), v, k, 1e-5)
        np.testing.assert_allclose(ev.conductance[:, :, k] / current_scale, current / current_scale, atol=1e-6)
        np.testing.assert_allclose(ev.capacitance[:, :, k] / charge_scale, charge / charge_scale, atol=1e-6)


def test_the_irb_slope_series_meets_its_closed_form():
    z = np.linspace(0.05, 0.2, 31)
    t = np.tan(z)
    closed = (t * t * z * t * t - (t - z) * (t * t + 2 * z * t * (1 + t * t))) / (z * z * t**4)
    assert gummel_poon._dh_dz(0.05, np.tan(0.05)) == pytest.approx(closed[0], rel=1e-12)
    np.testing.assert_allclose([gummel_poon._dh_dz(zk, tk) for zk, tk in zip(z, t)], closed, rtol=1e-9)


def test_small_signal_drops_only_the_base_resistance_partials_and_the_substrate_diode():
    # ngspice's bjtacld.c stamps gx as a plain conductance and the substrate junction's capacitance alone
    card, _ = _card("2n2222-like")
    v = _points_inside(bjt.build([card] * 1000), 1000, seed=3)
    ev = bjt.evaluate(bjt.build([card] * len(v)), v)
    difference = ev.conductance - ev.small_signal
    assert np.abs(difference[:, 2, bjt.BE]).max() > 0 and np.abs(difference[:, 2, bjt.BC]).max() > 0
    assert (difference[:, 3, bjt.CS] >= 1e-12).all()  # a vertical device's substrate diode: GMIN at least
    assert not ev.small_signal[:, 3:].any()
    difference[:, 2, bjt.BE] = difference[:, 2, bjt.BC] = difference[:, 3, bjt.CS] = 0
    assert not difference.any()


def test_node_form_obeys_kirchhoff():
    card, _ = _card("2n2222-like")
    v = _points_inside(bjt.build([card] * 1000), 1000, seed=5)
    ev = bjt.evaluate(bjt.build([card] * len(v)), v)
    for jacobian, charges in ((ev.conductance, False), (ev.capacitance, True)):
        nodes = node_matrix(bjt.TOPOLOGY, jacobian, charges=charges)
        scale = np.abs(nodes).max()
        np.testing.assert_allclose(nodes.sum(axis=1) / scale, 0, atol=1e-14)  # currents into the device sum to 0
        np.testing.assert_allclose(nodes.sum(axis=2) / scale, 0, atol=1e-14)  # a common shift changes nothing


def test_limit_touches_only_the_junctions():
    card, _ = _card("2n3906-like")
    q = bjt.build([card] * 500)
    rng = np.random.default_rng(1)
    new, old = rng.uniform(-3, 3, (500, 6)), rng.uniform(-1, 1, (500, 6))
    v, limited = bjt.limit(q, new, old)
    np.testing.assert_array_equal(v[:, [bjt.BX, bjt.BB, bjt.CS]], new[:, [bjt.BX, bjt.BB, bjt.CS]])  # lateral: bs
    assert limited.any() and (v[limited] != new[limited]).any(axis=1).all()
    assert (v[~limited] == new[~limited]).all()


@pytest.mark.ngspice
@needs_ngspice
def test_a_newton_solve_on_this_api_reaches_ngspices_operating_point():
    """A common-emitter stage (RC 1 kΩ and RB 100 kΩ from 5 V) solved with initial, limit, evaluate."""
    kind, model, _, _ = CARDS["2n2222-like"]
    q = bjt.build([resolve_model(kind, model)])
    nodes = bjt.TOPOLOGY.nodes  # c b e s #c #b #e; e and s grounded
    resistors = [("c", "#c", q.collector_conductance[0]), ("e", "#e", q.emitter_conductance[0])]
    linear, source = newton.conductance_matrix(nodes, resistors, [("c", 1e-3, 5.0), ("b", 1e-5, 5.0)])
    volts = newton.solve(bjt, q, ["c", "b", "#c", "#b", "#e"], linear, source)
    deck = ["vcc vcc 0 5", "rc vcc c 1k", "rb vcc b 100k", "q1 c b 0 0 qm"]
    deck += [f".model qm {kind} " + " ".join(f"{k}={v!r}" for k, v in model.items()), f".options {TIGHT}"]
    ref = ngspice.run_op("stage\n" + "\n".join(deck) + "\n.end\n", ["v(c)", "v(b)"])
    assert volts[nodes.index("c")] == pytest.approx(ref["v(c)"], rel=1e-8)
    assert volts[nodes.index("b")] == pytest.approx(ref["v(b)"], rel=1e-8)


def test_controls_of_another_shape_raise_rather_than_reach_past_the_parameters():
    q = bjt.build([resolve_model("npn", {})] * 2)
    with pytest.raises(ValueError, match=r"shape \(2, 6\)"):
        bjt.evaluate(q, np.zeros((3, 6)))
    with pytest.raises(ValueError, match=r"shape \(2, 6\)"):
        bjt.limit(q, np.zeros((2, 6)), np.zeros((2, 5)))
