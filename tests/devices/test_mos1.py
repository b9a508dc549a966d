"""The level-1 MOSFET against ngspice 39 at many bias points (vds < 0 included), its derivatives against finite
differences, Meyer's capacitances against closed forms, and its limiting against a scalar reading of mos1load.c."""

from __future__ import annotations

import numpy as np
import pytest

from netc.compiler.devices import mos1
from netc.compiler.devices.models import resolve_model
from netc.compiler.devices.mos1_parameters import oxide_capacitance
from netc.compiler.devices.op_vectors import op_vectors
from tests.devices import newton
from tests.devices.numeric import compare, jacobian_column
from tests.devices.reference import parse_showmod, run_points
from tests.devices.test_junction import _fetlim, _limvds, _pnjlim
from tests.support import ngspice

needs_ngspice = pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")
TIGHT = "reltol=1e-9 vntol=1e-12 abstol=1e-15"
INSTANCE = {
    "width": "w",
    "length": "l",
    "area_drain": "ad",
    "area_source": "as",
    "perimeter_drain": "pd",
    "perimeter_source": "ps",
    "squares_drain": "nrd",
    "squares_source": "nrs",
    "m": "m",
}

#: name -> (type, model card, instance parameters, temperature [°C]); netc's own values
CARDS = {
    "nmos-defaults": ("nmos", {}, {}, 27.0),
    "2n7000-like": (
        "nmos",
        {
            **{"VTO": 1.8, "KP": 2e-5, "LAMBDA": 0.01, "RD": 1.5, "RS": 0.5, "CBD": 30e-12, "CBS": 35e-12},
            **{"PB": 0.8, "CGSO": 5e-10, "CGDO": 2e-10, "IS": 1e-14, "GAMMA": 0.4, "PHI": 0.7, "TOX": 50e-9},
        },
        {"width": 0.01, "length": 2e-6},
        27.0,
    ),
    "nsub-derived": (
        "nmos",
        {
            **{"TOX": 20e-9, "NSUB": 1e16, "NSS": 1e10, "U0": 500, "LAMBDA": 0.02, "CJ": 2e-4, "CJSW": 1e-9},
            **{"MJ": 0.5, "MJSW": 0.33, "JS": 1e-4, "LD": 0.1e-6, "CGSO": 3e-10, "CGDO": 3e-10, "CGBO": 2e-10},
        },
        {"width": 10e-6, "length": 1e-6, "area_drain": 20e-12, "area_source": 25e-12, "m": 2.0}
        | {"perimeter_drain": 14e-6, "perimeter_source": 15e-6},
        27.0,
    ),
    "pmos-sheet": (
        "pmos",
        {"TOX": 25e-9, "NSUB": 2e16, "TPG": -1, "LAMBDA": 0.03, "CJ": 3e-4, "CBD": 1e-14, "GAMMA": 0.5, "RSH": 20},
        {"width": 20e-6, "length": 2e-6, "squares_drain": 2.0, "squares_source": 0.5},
        27.0,
    ),
    "hot": (
        "nmos",
        {"TOX": 20e-9, "VTO": 0.7, "KP": 5e-5, "CJ": 2e-4, "PB": 0.9, "IS": 1e-15, "GAMMA": 0.3, "FC": 0.4},
        {"width": 10e-6, "length": 1e-6, "area_drain": 2e-11},
        85.0,
    ),
}
VECTORS = ["vgs", "vds", "vbs", "id", "gm", "gds", "gmbs", "cgs", "cgd", "cgb", "cbd", "cbs", "gbd", "gbs"]
VECTORS += ["ibd", "ibs", "von", "vdsat"]
#: the vectors only the operating point's report has (`netc.compiler.devices.op_vectors`)
REPORT = ["is", "ib", "ig", "vbd", "qgs", "qgd", "qgb", "qbd", "qbs", "rd", "rs", "drainconductance"]
REPORT += ["sourceconductance", "cbd0", "cbdsw0", "cbs0", "cbssw0", "drainvcrit", "sourcevcrit", "p"]


def _card(name):
    kind, model, instance, temp = CARDS[name]
    card = resolve_model(kind, model, temp=temp)
    assert not card.errors
    return card, instance


def _biases(d: mos1.Mos1s, n: int, seed: int) -> np.ndarray:
    """(vgs, vds, vbs) in n-type terms: a grid, random points, and the region edges of each mode."""
    rng = np.random.default_rng(seed)
    grid = np.array([(g, s, b) for g in np.linspace(-1, 5, 9) for s in np.linspace(-5, 5, 9) for b in (-4, -1, 0, 0.5)])
    random = np.column_stack([rng.uniform(-1, 5, n), rng.uniform(-5, 5, n), rng.uniform(-5, 0.7, n)])
    vto, phi = d.polarity[0] * d.vto[0], d.phi[0]
    edges = [
        (vto, 1.0, 0.0),  # the threshold
        (vto + 1e-6, 1.0, 0.0),
        (vto + 1.0, 1.0, 0.0),  # saturation meets triode
        (vto + 1.0, 1.0 + 1e-6, 0.0),
        (vto + 1.0, 0.0, 0.0),  # vds = 0: the modes meet
        (vto + 1.0, -1e-9, 0.0),
        (vto - phi / 2, 0.5, 0.0),  # Meyer's regions
        (vto - phi, 0.5, 0.0),
        (vto + 0.5, 0.2, 1e-9),  # vbs = 0
        (vto + 0.5, -2.0, -0.0776),  # the bulk diode's tail
    ]
    return np.concatenate([grid, random, np.array(edges)])


@pytest.mark.ngspice
@needs_ngspice
@pytest.mark.parametrize("name", CARDS)
def test_mosfet_vectors_match_ngspice(name, worst):
    kind, model, instance, temp = CARDS[name]
    card, _ = _card(name)
    biases = _biases(mos1.build([card], **instance), 80, seed=len(name))
    sign = 1.0 if kind == "nmos" else -1.0
    points = sign * np.column_stack([biases[:, 1], biases[:, 0], np.zeros(len(biases)), biases[:, 2]])  # d g s b
    element = "m{n} {d} {g} {s} {b} mm " + " ".join(f"{INSTANCE[k]}={v!r}" for k, v in instance.items())
    options = TIGHT + (f" temp={temp!r}" if temp != 27.0 else "")
    models = [f".model mm {kind} " + " ".join(f"{k}={v!r}" for k, v in model.items())]
    ref = run_points(element, ["d", "g", "s", "b"], points, VECTORS + REPORT, models=models, options=options)
    d = mos1.build([card] * len(points), **instance)
    t = d.polarity
    controls = np.column_stack([t * ref["vgs"], t * ref["vds"], t * ref["vbs"]])
    ev = mos1.evaluate(d, controls)
    nodes = np.column_stack([points, np.full((len(points), 2), np.nan)])  # the internal nodes: not ngspice's to read
    report = op_vectors("mosfet", d, ev, controls, nodes)
    assert (ref["vds"] < 0).sum() > 50  # the reversed mode is exercised
    for vector in ["id", "ibd", "ibs"]:
        compare(worst, ("M", name, vector), ev.vectors[vector], ref[vector], rtol=1e-9, atol=1e-15)
    for vector in ["gm", "gds", "gmbs", "gbd", "gbs"]:
        compare(worst, ("M", name, vector), ev.vectors[vector], ref[vector], rtol=1e-6, atol=1e-16)
    for vector in ["cgs", "cgd", "cgb", "cbd", "cbs"]:
        compare(worst, ("M", name, vector), ev.vectors[vector], ref[vector], rtol=1e-6, atol=1e-21)
    for vector in ["von", "vdsat"]:
        compare(worst, ("M", name, vector), ev.vectors[vector], ref[vector], rtol=1e-9, atol=1e-15)
    for vector in ["is", "ib", "ig", "vbd", "p", "drainvcrit", "sourcevcrit"]:
        compare(worst, ("M", name, vector), report[vector], ref[vector], rtol=1e-9, atol=1e-15)
    for vector in ["qgs", "qgd", "qgb", "qbd", "qbs", "cbd0", "cbdsw0", "cbs0", "cbssw0"]:
        compare(worst, ("M", name, vector), report[vector], ref[vector], rtol=1e-6, atol=1e-24)
    for vector in ["rd", "rs", "drainconductance", "sourceconductance"]:
        compare(worst, ("M", name, vector), report[vector], ref[vector], rtol=1e-12, atol=1e-300)
    assert list(report)[: len(ev.vectors)] == list(ev.vectors)  # the kernel's own, unchanged, first


@pytest.mark.ngspice
@needs_ngspice
@pytest.mark.parametrize("name", ["nsub-derived", "pmos-sheet", "2n7000-like"])
def test_derived_defaults_are_ngspices(name):
    kind, model, _, _ = CARDS[name]
    card, _ = _card(name)
    cards = [
        "vd d 0 1",
        "vg g 0 1",
        "m1 d g 0 0 mm",
        f".model mm {kind} " + " ".join(f"{k}={v!r}" for k, v in model.items()),
    ]
    shown = parse_showmod(cards, "m1")
    for parameter in ("VTO", "KP", "GAMMA", "PHI", "U0"):
        assert float(shown[parameter.lower()]) == pytest.approx(card[parameter], rel=1e-5), parameter


def _inside(d: mos1.Mos1s, biases: np.ndarray) -> np.ndarray:
    """The biases at least 3 mV from every edge where a one-sided slope changes."""
    vgs, vds, vbs = biases.T
    forward = vds >= 0
    vbx = np.where(forward, vbs, vbs - vds)
    vgx = np.where(forward, vgs, vgs - vds)
    sqrt_phi = np.sqrt(d.phi[0])
    sarg = np.where(vbx <= 0, np.sqrt(np.abs(d.phi[0] - vbx)), np.maximum(0, sqrt_phi - vbx / (2 * sqrt_phi)))
    vgst = vgx - (d.polarity[0] * d.vbi[0] + d.gamma[0] * sarg)
    vt, dep = d.vt[0], d.depcap[0]
    distances = [vgst, np.abs(vds) - vgst, vds, vbx, vbs + 3 * vt, vbs - vds + 3 * vt, vbs - dep, vbs - vds - dep]
    return biases[np.min(np.abs(np.array(distances)), axis=0) > 3e-3]


@pytest.mark.parametrize("name", CARDS)
def test_conductances_and_junction_capacitances_are_the_derivatives(name):
    card, instance = _card(name)
    rng = np.random.default_rng(11)
    biases = np.column_stack([rng.uniform(-1, 5, 2000), rng.uniform(-5, 5, 2000), rng.uniform(-5, 0.7, 2000)])
    biases = _inside(mos1.build([card], **instance), biases)
    d = mos1.build([card] * len(biases), **instance)
    v = d.polarity[:, None] * biases
    ev = mos1.evaluate(d, v)
    current_scale = np.abs(ev.conductance).max(axis=2) + 1e-30
    charge_scale = np.abs(ev.capacitance).max(axis=2) + 1e-36
    for k in range(3):
        current, charge = jacobian_column(lambda x: mos1.evaluate(d, x), v, k, 1e-5)
        np.testing.assert_allclose(ev.conductance[:, :, k] / current_scale, current / current_scale, atol=1e-6)
        bulk = slice(3, 5)  # Meyer's gate capacitances are not derivatives of a charge; the junctions' are
        np.testing.assert_allclose(
            ev.capacitance[:, bulk, k] / charge_scale[:, bulk], charge[:, bulk] / charge_scale[:, bulk], atol=1e-6
        )


def test_small_signal_differs_only_in_ngspices_forward_body_term():
    card, instance = _card("nsub-derived")
    biases = np.array([[2.0, 1.0, -1.0], [2.0, 1.0, 0.3], [2.0, -1.0, 0.3]])
    d = mos1.build([card] * 3, **instance)
    ev = mos1.evaluate(d, biases)
    np.testing.assert_array_equal(ev.conductance[0], ev.small_signal[0])  # vbs < 0: both exact
    assert ev.conductance[1, 0, mos1.BS] != ev.small_signal[1, 0, mos1.BS]
    np.testing.assert_allclose(ev.small_signal[1, 0, mos1.BS], ev.vectors["gmbs"][1], rtol=1e-15)


def test_meyer_capacitances_against_closed_forms():
    card = resolve_model("NMOS", {"TOX": 20e-9, "VTO": 0.8, "CGSO": 3e-10, "CGDO": 2e-10, "CGBO": 1e-10})
    w, length = 10e-6, 2e-6
    d = mos1.build([card] * 4, width=w, length=length)
    cox = oxide_capacitance(20e-9) * w * length
    vgs = np.array([3.0, 3.0, -2.0, 3.0])
    vds = np.array([5.0, 1e-9, 1.0, -5.0])
    ev = mos1.evaluate(d, np.column_stack([vgs, vds, np.zeros(4)]))
    cgs, cgd, cgb = (ev.vectors[k] for k in ("cgs", "cgd", "cgb"))
    # saturation: 2/3 Cox on the source, none on the drain
    assert cgs[0] == pytest.approx(2 / 3 * cox + 3e-10 * w, rel=1e-12) and cgd[0] == pytest.approx(2e-10 * w, rel=1e-12)
    # vds -> 0 in triode: Cox/2 each
    assert cgs[1] == pytest.approx(cox / 2 + 3e-10 * w, rel=1e-6) and cgd[1] == pytest.approx(
        cox / 2 + 2e-10 * w, rel=1e-6
    )
    # accumulation (vgs - von below -phi): Cox to the bulk
    assert cgb[2] == pytest.approx(cox + 1e-10 * length, rel=1e-12) and cgs[2] == pytest.approx(3e-10 * w, rel=1e-12)
    # vds < 0 in saturation: the drain acts as the source
    assert cgd[3] == pytest.approx(2 / 3 * cox + 2e-10 * w, rel=1e-12) and cgs[3] == pytest.approx(3e-10 * w, rel=1e-12)


def _limit_scalar(new, old, von, vt, svcrit, dvcrit):
    """mos1load.c's limiting block for one n-type device."""
    vgs, vds, vbs = new
    vgs_o, vds_o, vbs_o = old
    vbd, vgd, vgdo = vbs - vds, vgs - vds, vgs_o - vds_o
    if vds_o >= 0:
        vgs = _fetlim(vgs, vgs_o, von)
        vds = _limvds(vgs - vgd, vds_o)
    else:
        vgd = _fetlim(vgd, vgdo, von)
        vds = -_limvds(-(vgs - vgd), -vds_o)
        vgs = vgd + vds
    if vds >= 0:
        vbs, hit = _pnjlim(vbs, vbs_o, vt, svcrit)
    else:
        vbd, hit = _pnjlim(vbd, vbs_o - vds_o, vt, dvcrit)
        vbs = vbd + vds
    return (vgs, vds, vbs), hit


@pytest.mark.parametrize("kind", ["NMOS", "PMOS"])
def test_limit_is_mos1loads_rule(kind):
    card = resolve_model(kind, {"VTO": 0.9 if kind == "NMOS" else -0.9, "IS": 1e-13})
    rng = np.random.default_rng(2)
    n = 3000
    d = mos1.build([card] * n)
    t = d.polarity[:, None]
    new, old = rng.uniform(-6, 8, (n, 3)), rng.uniform(-3, 5, (n, 3))
    von = rng.uniform(0.5, 1.5, n)
    v, limited = mos1.limit(d, t * new, t * old, von=t[:, 0] * von)
    for k in range(n):
        expected, hit = _limit_scalar(new[k], old[k], von[k], d.vt[k], d.source_vcrit[k], d.drain_vcrit[k])
        np.testing.assert_allclose(t[k, 0] * v[k], expected, rtol=1e-14, atol=1e-14)
        assert limited[k] == hit


def test_initial_guess_is_ngspices():
    card = resolve_model("PMOS", {"VTO": -0.7})
    d = mos1.build([card])
    np.testing.assert_allclose(mos1.initial(d)[0], [-0.7, 0.0, 1.0], rtol=1e-12)  # vgs = VTO, vbs = -type


def test_a_channel_length_that_vanishes_is_refused():
    with pytest.raises(ValueError, match="effective channel length"):
        mos1.build([resolve_model("NMOS", {"LD": 1e-6})], length=2e-6)


@pytest.mark.ngspice
@needs_ngspice
@pytest.mark.parametrize("vin", [0.5, 2.2, 3.0, 5.0])
def test_a_newton_solve_on_this_api_reaches_ngspices_operating_point(vin):
    """A resistor-loaded inverter (10 kΩ from 5 V) in cut-off, saturation and triode, with RD and RS."""
    kind, model, instance, _ = CARDS["2n7000-like"]
    d = mos1.build([resolve_model(kind, model)], **instance)
    nodes = mos1.TOPOLOGY.nodes  # d g s b #d #s; s and b grounded, the gate driven
    resistors = [("d", "#d", d.drain_conductance[0]), ("s", "#s", d.source_conductance[0])]
    linear, source = newton.conductance_matrix(nodes, resistors, [("d", 1e-4, 5.0), ("g", 1.0, vin)])
    volts = newton.solve(
        mos1, d, ["d", "g", "#d", "#s"], linear, source, limit_options=lambda ev: {"von": ev.vectors["von"]}
    )
    element = "m1 d g 0 0 mm " + " ".join(f"{INSTANCE[k]}={v!r}" for k, v in instance.items())
    deck = ["vdd vdd 0 5", "rl vdd d 10k", f"vin in 0 {vin!r}", "rg in g 1", element]
    deck += [f".model mm {kind} " + " ".join(f"{k}={v!r}" for k, v in model.items()), f".options {TIGHT}"]
    ref = ngspice.run_op("inverter\n" + "\n".join(deck) + "\n.end\n", ["v(d)"])
    assert volts[nodes.index("d")] == pytest.approx(ref["v(d)"], rel=1e-8)
