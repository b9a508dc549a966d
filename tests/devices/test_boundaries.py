"""Derivatives right at the region edges: on each side of an edge the analytic Jacobian is the one-sided
derivative of that side's formula, and the currents are continuous across the edge where ngspice's are."""

from __future__ import annotations

import numpy as np
import pytest

from netc.compiler.devices import bjt, diode, jfet, mos1
from netc.compiler.devices.evaluation import terminal_currents
from netc.compiler.devices.models import resolve_model

EPSILON, STEP = 1e-7, 1e-6  # how far inside a region, and the difference step


def _one_sided(kind, devices, x, column, side):
    """d current / d x[:, column] and d charge / d x[:, column] from one side: fourth-order one-sided differences."""
    weights = (-25 / 12, 4.0, -3.0, 4 / 3, -1 / 4)
    current = charge = 0.0
    for j, w in enumerate(weights):
        shifted = x.copy()
        shifted[:, column] += side * j * STEP
        ev = kind.evaluate(devices, shifted)
        current, charge = current + w * ev.current, charge + w * ev.charge
    return current / (side * STEP), charge / (side * STEP)


def _check(kind, card, edges, *, charges=True, continuous=True, build=None):
    """``edges``: (controls at an edge, the column crossing it)."""
    for v0, column in edges:
        v0 = np.array([v0], dtype=float)
        devices = (build or kind.build)([card])
        values, slopes = [], []
        for side in (-1.0, 1.0):
            x = v0.copy()
            x[:, column] += side * EPSILON
            ev = kind.evaluate(devices, x)
            current, charge = _one_sided(kind, devices, x, column, side)
            scale = np.abs(ev.conductance).max() + 1e-30
            np.testing.assert_allclose(ev.conductance[:, :, column] / scale, current / scale, atol=1e-5)
            if charges:
                scale = np.abs(ev.capacitance).max() + 1e-36
                np.testing.assert_allclose(ev.capacitance[:, :, column] / scale, charge / scale, atol=1e-5)
            values.append(terminal_currents(kind.TOPOLOGY, ev.current))
            slopes.append(np.abs(ev.conductance).max())
        if continuous:  # no more change across the 2 EPSILON between the sides than the slopes allow
            allowed = 1e-9 * np.abs(values[0]).max() + 4 * EPSILON * max(slopes) + 1e-18
            assert np.abs(values[1] - values[0]).max() <= allowed


def test_diode_edges():
    card = resolve_model("D", {"BV": 6.0, "CJO": 1e-12, "TT": 1e-9, "M": 0.4, "VJ": 0.7})
    d = diode.build([card])
    edges = [([-3 * d.vte[0]], 0), ([-d.breakdown[0]], 0), ([d.depletion[0][0]], 0)]
    _check(diode, card, edges)


def test_bjt_edges():
    model = {"IS": 1e-15, "ISE": 1e-14, "ISC": 1e-14, "CJE": 1e-12, "CJC": 1e-12, "XCJC": 0.7, "IKF": 0.1}
    model |= {"VAF": 50, "RB": 20, "CJS": 1e-12, "ISS": 1e-16}
    card = resolve_model("NPN", model)
    q = bjt.build([card])
    vt = q.vt[0]

    def at(vbe=0.6, vbc=-1.0, vbx=-1.0, vcs=2.0):
        return [vbe, vbc, vbx, 0.01, vcs, 0.0]

    edges = [
        (at(vbe=-3 * vt), bjt.BE),
        (at(vbe=-3 * vt * 1.5), bjt.BE),  # NE's tail
        (at(vbe=q.be_depletion[0][0]), bjt.BE),
        (at(vbc=-3 * vt), bjt.BC),
        (at(vbc=-3 * vt * 2), bjt.BC),  # NC's tail
        (at(vbc=q.bc_depletion[0][0]), bjt.BC),
        (at(vbx=q.bc_depletion[0][0]), bjt.BX),
        (at(vcs=3 * vt), bjt.CS),  # the substrate diode's tail, vsub = -v(#c, s)
        (at(vcs=0.0), bjt.CS),
    ]
    _check(bjt, card, edges)


def test_bjt_diffusion_charge_at_zero_vbe():
    """At vbe = 0 ngspice switches the diffusion charge from TF cbe to TF cbe (1 + XTF...)/qb: its value is
    continuous there (cbe = 0) but not its slope, and each side's capacitance is that side's derivative."""
    card = resolve_model("NPN", {"TF": 1e-9, "VAF": 5.0, "CJE": 1e-12, "XTF": 2.0})
    _check(bjt, card, [([0.0, -3.0, -3.0, 0.0, 1.0, 0.0], bjt.BE)])


def test_mosfet_edges():
    card = resolve_model("NMOS", {"TOX": 2e-8, "VTO": 0.8, "GAMMA": 0.5, "LAMBDA": 0.02, "CJ": 1e-4, "FC": 0.5})
    build = lambda models: mos1.build(models, width=1e-5, length=1e-6, area_drain=1e-11, area_source=1e-11)
    d = build([card])
    von0 = d.vto[0]  # at vbs = 0
    edges = [
        ([von0, 1.0, 0.0], mos1.GS),  # the threshold
        ([von0 + 1.0, 1.0, 0.0], mos1.DS),  # saturation meets triode
        ([von0 + 1.0, 0.0, 0.0], mos1.DS),  # the modes meet
        ([von0 + 1.0, 1.5, 0.0], mos1.BS),  # vbs = 0: the body term's two forms
        ([von0 + 1.0, 1.5, d.depcap[0]], mos1.BS),  # the bulk junction's FC linearisation
    ]
    # Meyer's capacitances have no charge to differentiate: currents only
    _check(mos1, card, edges, charges=False, build=build)


def test_mosfet_bulk_diode_drops_its_exponential_below_three_vt():
    """ngspice's reverse bulk diode is -Is + GMIN v below -3 vt: a step of Is e^-3 in current, kept."""
    card = resolve_model("NMOS", {"IS": 1e-9})
    d = mos1.build([card, card])
    edge = -3 * d.vt[0]
    ev = mos1.evaluate(d, np.array([[0.0, 0.0, edge - 1e-9], [0.0, 0.0, edge + 1e-9]]))
    jump = ev.current[1, 2] - ev.current[0, 2]
    assert jump == pytest.approx(1e-9 * np.exp(-3), rel=1e-4)


def test_jfet_edges():
    card = resolve_model("NJF", {"VTO": -2.0, "BETA": 1e-3, "LAMBDA": 0.02, "B": 0.8, "CGS": 1e-12, "CGD": 1e-12})
    j = jfet.build([card])
    vto, vt, depcap = j.vto[0], j.vt[0], j.depletion[0][0]

    def at(vgs, vds):
        return [vgs, vgs - vds]

    edges = [
        (at(vto, 1.0), jfet.GS),  # the threshold
        (at(-1.0, 1.0), jfet.GD),  # saturation meets the linear region (vgst = vds)
        (at(-1.0, 0.0), jfet.GD),  # the modes meet
        (at(-3 * vt, 1.0), jfet.GS),  # the gate diode's tail
        (at(depcap, 0.1), jfet.GS),  # FC linearisation
    ]
    _check(jfet, card, edges)
