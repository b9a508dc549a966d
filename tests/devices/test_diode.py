"""The diode against ngspice 39 at many bias points, and its derivatives against finite differences."""

from __future__ import annotations

import numpy as np
import pytest

from netc.compiler.devices import diode
from netc.compiler.devices.models import resolve_model
from netc.compiler.devices.op_vectors import op_vectors
from tests.devices.numeric import compare, derivative
from tests.devices.reference import run_points
from tests.devices.test_junction import _pnjlim
from tests.support import ngspice

needs_ngspice = pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")
RNG = np.random.default_rng(4148)

#: name -> (model card, instance parameters, circuit temperature [°C]); the values are netc's own, chosen to
#: resemble the parts named, not copied from any vendor file
CARDS = {
    "defaults": ({}, {}, 27.0),
    "1n4148-like": (
        {"IS": 2.5e-9, "N": 1.75, "RS": 0.6, "CJO": 4e-12, "M": 0.35, "VJ": 0.65, "TT": 5e-9, "BV": 100, "IBV": 1e-7},
        {},
        27.0,
    ),
    "zener-like": (
        {"IS": 5e-14, "N": 1.05, "BV": 5.1, "IBV": 2e-3, "NBV": 1.3, "CJO": 8e-11, "VJ": 0.8, "M": 0.45, "FC": 0.6},
        {"area": 2.0, "m": 3.0},
        27.0,
    ),
    "hot": (
        {"IS": 1e-15, "N": 1.1, "CJO": 1e-12, "TT": 1e-9, "EG": 1.0, "XTI": 2.5, "BV": 12, "TNOM": 20, "RS": 3},
        {"area": 1.5},
        85.0,
    ),
    "limited": ({"M": 0.95, "VJ": 3.0, "CJO": 1e-12, "TT": 2e-9}, {}, 27.0),
    "knees": (
        {"IS": 2e-9, "N": 1.9, "IKF": 4e-3, "IKR": 2e-4, "BV": 40, "IBV": 1e-5, "CJO": 2e-12, "TT": 3e-8, "RS": 0.5},
        {"area": 1.5, "m": 2.0},
        27.0,
    ),
    "forward knee": ({"IS": 1e-12, "IKF": 1e-3, "TT": 1e-9, "CJO": 1e-12, "N": 1.2}, {}, 50.0),
    "recombination": (
        {
            "IS": 2.5e-9,
            "N": 1.8,
            "ISR": 1.5e-9,
            "NR": 2.0,
            "RS": 0.55,
            "CJO": 4e-12,
            "M": 0.33,
            "VJ": 0.5,
            "IKF": 0.04,
            "TT": 1.1e-8,
            "BV": 100,
            "IBV": 1e-4,
        },
        {},
        27.0,
    ),  # fmt: skip
    "recombination hot": (
        {"IS": 1e-14, "ISR": 2e-12, "NR": 1.7, "M": 0.5, "VJ": 0.8, "CJO": 2e-12, "TT": 2e-9, "EG": 1.2, "XTI": 2.0},
        {"area": 2.0, "m": 3.0},
        70.0,
    ),
}


def _voltages(model) -> np.ndarray:
    """A grid, random points, and the region edges: the reverse tail, -BV, FC VJ."""
    bv = model.get("BV", 8.0)
    grid = np.linspace(-1.3 * bv, 1.0, 121)
    edges = [-bv - 1e-3, -bv, -bv + 1e-3, -3 * 0.0259, -0.0775, 0.3, 0.325, 0.5, 0.6]
    return np.concatenate([grid, RNG.uniform(-1.3 * bv, 1.0, 60), edges])


def _build(name):
    model, instance, temp = CARDS[name]
    card = resolve_model("D", model, temp=temp)
    assert not card.errors
    return card, instance, temp


def _deck(name, volts):
    model, instance, temp = CARDS[name]
    options = f"temp={temp!r}" if temp != 27.0 else ""
    element = "d{n} {a} 0 dm " + " ".join(f"{k}={v!r}" for k, v in instance.items())
    card = ".model dm d " + " ".join(f"{k}={v!r}" for k, v in model.items())
    return run_points(
        element, ["a"], volts[:, None], ["vd", "id", "gd", "cd", "charge", "p"], models=[card], options=options
    )


@pytest.mark.ngspice
@needs_ngspice
@pytest.mark.parametrize("name", CARDS)
def test_diode_vectors_match_ngspice(name, worst):
    card, instance, _ = _build(name)
    volts = _voltages(CARDS[name][0])
    ref = _deck(name, volts)
    devices = diode.build([card] * len(volts), **instance)
    ev = diode.evaluate(devices, ref["vd"][:, None])
    compare(worst, ("D", name, "id"), ev.vectors["id"], ref["id"], rtol=1e-9, atol=1e-15)
    compare(worst, ("D", name, "gd"), ev.vectors["gd"], ref["gd"], rtol=1e-6, atol=1e-16)
    compare(worst, ("D", name, "cd"), ev.vectors["cd"], ref["cd"], rtol=1e-6, atol=1e-21)
    # only the operating point's report has these (`netc.compiler.devices.op_vectors`): the cathode is ground
    nodes = np.column_stack([volts, np.zeros(len(volts)), np.full(len(volts), np.nan)])
    report = op_vectors("diode", devices, ev, ref["vd"][:, None], nodes)
    np.testing.assert_array_equal(report["vd"], ref["vd"])
    compare(worst, ("D", name, "charge"), report["charge"], ref["charge"], rtol=1e-6, atol=1e-24)
    finite = np.isfinite(ref["p"])  # without RS ngspice 39's p is id vd + id^2 / 0
    assert finite.all() == (devices.series_conductance != 0).all()
    compare(worst, ("D", name, "p"), report["p"][finite], ref["p"][finite], rtol=1e-9, atol=1e-15)
    np.testing.assert_array_equal(ev.current[:, 0], ev.vectors["id"])


@pytest.mark.ngspice
@needs_ngspice
def test_series_resistance_is_rs_over_area_and_m():
    volts = np.linspace(0.5, 1.2, 8)
    card = {"IS": 1e-12, "RS": 7.0}
    ref = run_points(
        "d{n} {a} 0 dm area=2 m=3",
        ["a"],
        volts[:, None],
        ["vd", "id"],
        models=[".model dm d " + " ".join(f"{k}={v!r}" for k, v in card.items())],
        options="reltol=1e-12 vntol=1e-14 abstol=1e-20",
    )
    devices = diode.build([resolve_model("D", card)] * len(volts), area=2.0, m=3.0)
    assert devices.internal["#a"].all()
    # the drop across RS/(area m) carries the junction current
    np.testing.assert_allclose((volts - ref["vd"]) * devices.series_conductance, ref["id"], rtol=1e-8)
    np.testing.assert_allclose(devices.series_conductance, 6.0 / 7.0, rtol=1e-15)


@pytest.mark.parametrize("name", CARDS)
def test_conductance_and_capacitance_are_the_derivatives(name):
    # with ISR, ngspice's conductance is not its current's derivative but where M = 0 (`diode._recombination`);
    # test_diode_vectors_match_ngspice holds it to ngspice's at any M
    model, instance, temp = CARDS[name]
    card = resolve_model("D", {**model, "M": 0.0} if "ISR" in model else model, temp=temp)
    volts = _voltages(CARDS[name][0])
    devices = diode.build([card] * len(volts), **instance)
    edges = np.concatenate([[-devices.breakdown[0], -3 * devices.vte[0], devices.depletion[0][0]]])
    volts = volts[np.min(np.abs(volts[:, None] - edges[None, :]), axis=1) > 2e-3]
    devices = diode.build([card] * len(volts), **instance)
    ev = diode.evaluate(devices, volts[:, None])
    step = 1e-5 * np.maximum(1.0, np.abs(volts))
    current = derivative(lambda v: diode.evaluate(devices, v[:, None]).current[:, 0], volts, step)
    charge = derivative(lambda v: diode.evaluate(devices, v[:, None]).charge[:, 0], volts, step)
    np.testing.assert_allclose(ev.conductance[:, 0, 0], current, rtol=1e-6, atol=1e-20)
    np.testing.assert_allclose(ev.capacitance[:, 0, 0], charge, rtol=1e-6, atol=1e-24)
    np.testing.assert_array_equal(ev.small_signal, ev.conductance)


def test_limit_is_pnjlim_and_mirrors_it_in_breakdown():
    card = resolve_model("D", {"BV": 6.0, "N": 1.2})
    new, old = RNG.uniform(-9, 2, 2000), RNG.uniform(-9, 1, 2000)
    devices = diode.build([card] * len(new))
    v, limited = diode.limit(devices, new[:, None], old[:, None])
    bv, vte, vtb, vcrit = devices.breakdown[0], devices.vte[0], devices.vte_breakdown[0], devices.vcrit[0]
    for k in range(len(new)):
        if new[k] < min(0.0, -bv + 10 * vtb):
            mirrored, hit = _pnjlim(-(new[k] + bv), -(old[k] + bv), vtb, vcrit)
            expected = -(mirrored + bv)
        else:
            expected, hit = _pnjlim(new[k], old[k], vte, vcrit)
        assert v[k, 0] == pytest.approx(expected, rel=1e-14, abs=1e-14) and limited[k] == hit


def test_newton_with_limiting_solves_a_diode_and_resistor():
    """5 V through 1 kΩ into a diode: the fixed point of i = (5 - v)/R = id(v), from ngspice's first guess."""
    card = resolve_model("D", {"IS": 1e-14})
    devices = diode.build([card])
    v = diode.initial(devices)
    for _ in range(100):
        ev = diode.evaluate(devices, v)
        g, i = ev.conductance[0, 0, 0] + 1e-3, ev.current[0, 0] - (5.0 - v[0, 0]) * 1e-3
        step = v - i / g
        v_next, limited = diode.limit(devices, step, v)
        if abs(v_next[0, 0] - v[0, 0]) < 1e-15 and not limited[0]:
            break
        v = v_next
    residual = diode.evaluate(devices, v).current[0, 0] - (5.0 - v[0, 0]) * 1e-3
    assert abs(residual) < 1e-15 and 0.6 < v[0, 0] < 0.75


def test_shapes_names_and_internal_node():
    card = resolve_model("D", {"RS": 2.0, "CJO": 1e-12})
    devices = diode.build([card, resolve_model("D", {})])
    ev = diode.evaluate(devices, np.array([[0.3], [-1.0]]))
    assert ev.current.shape == (2, 1) and ev.conductance.shape == (2, 1, 1) and ev.capacitance.shape == (2, 1, 1)
    assert devices.internal["#a"].tolist() == [True, False] and len(devices) == 2
    assert diode.TOPOLOGY.state_names("D1") == ["v_D1"]
    np.testing.assert_allclose(diode.initial(devices)[:, 0], devices.vcrit)


def test_voltages_of_another_shape_raise_rather_than_reach_past_the_parameters():
    devices = diode.build([resolve_model("D", {})] * 2)
    with pytest.raises(ValueError, match=r"shape \(2, 1\)"):
        diode.evaluate(devices, np.zeros((3, 1)))
    with pytest.raises(ValueError, match=r"shape \(2, 1\)"):
        diode.limit(devices, np.zeros((2, 1)), np.zeros((1, 1)))
