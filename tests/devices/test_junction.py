"""Shared junction physics: step limits against a line-by-line scalar reading of ngspice's devsup.c, and the
junction exponential and depletion charge against closed forms and finite differences."""

from __future__ import annotations

import math

import numpy as np
import pytest

from netc.compiler.devices.junction import (
    critical_voltage,
    depletion_charge,
    depletion_coefficients,
    fetlim,
    junction_current,
    limvds,
    pnjlim,
)
from netc.compiler.devices.temperature import (
    K_OVER_Q,
    REFTEMP,
    junction_at,
    potential_shift,
    saturation_current_at,
    silicon_gap,
)
from tests.devices.numeric import derivative

RNG = np.random.default_rng(17)


def _pnjlim(vnew, vold, vt, vcrit):
    """DEVpnjlim, one scalar at a time, as written in ngspice's devsup.c."""
    if vnew > vcrit and abs(vnew - vold) > vt + vt:
        if vold > 0:
            arg = (vnew - vold) / vt
            vnew = vold + vt * (2 + math.log(arg - 2)) if arg > 0 else vold - vt * (2 + math.log(2 - arg))
        else:
            vnew = vt * math.log(vnew / vt)
        return vnew, True
    if vnew < 0:
        arg = -1 * vold - 1 if vold > 0 else 2 * vold - 1
        if vnew < arg:
            return arg, True
    return vnew, False


def _fetlim(vnew, vold, vto):
    """DEVfetlim, one scalar at a time."""
    vtsthi, vtstlo, vtox, delv = abs(2 * (vold - vto)) + 2, abs(vold - vto) + 1, vto + 3.5, vnew - vold
    if vold >= vto:
        if vold >= vtox:
            if delv <= 0:
                if vnew >= vtox:
                    if -delv > vtstlo:
                        vnew = vold - vtstlo
                else:
                    vnew = max(vnew, vto + 2)
            elif delv >= vtsthi:
                vnew = vold + vtsthi
        else:
            vnew = max(vnew, vto - 0.5) if delv <= 0 else min(vnew, vto + 4)
    elif delv <= 0:
        if -delv > vtsthi:
            vnew = vold - vtsthi
    elif vnew <= vto + 0.5:
        if delv > vtstlo:
            vnew = vold + vtstlo
    else:
        vnew = vto + 0.5
    return vnew


def _limvds(vnew, vold):
    """DEVlimvds, one scalar at a time."""
    if vold >= 3.5:
        if vnew > vold:
            return min(vnew, 3 * vold + 2)
        return max(vnew, 2) if vnew < 3.5 else vnew
    return min(vnew, 4) if vnew > vold else max(vnew, -0.5)


def test_pnjlim_is_ngspices_rule_at_every_branch():
    vt, vcrit = 0.0258, 0.6
    new = np.concatenate([RNG.uniform(-8, 8, 3000), [0.61, 0.7, -0.5, 0.0, 5.0]])
    old = np.concatenate([RNG.uniform(-4, 2, 3000), [0.5, -0.2, 0.3, 0.0, 0.0]])
    v, limited = pnjlim(new, old, vt, vcrit)
    expected = [_pnjlim(a, b, vt, vcrit) for a, b in zip(new, old)]
    np.testing.assert_allclose(v, [e[0] for e in expected], rtol=1e-15, atol=0)
    np.testing.assert_array_equal(limited, [e[1] for e in expected])
    assert limited.any() and not limited.all()


def test_fetlim_is_ngspices_rule_at_every_branch():
    vto = 0.8
    new, old = RNG.uniform(-6, 10, 5000), RNG.uniform(-6, 10, 5000)
    np.testing.assert_array_equal(fetlim(new, old, vto), [_fetlim(a, b, vto) for a, b in zip(new, old)])


def test_limvds_is_ngspices_rule_at_every_branch():
    new, old = RNG.uniform(-3, 12, 5000), RNG.uniform(-3, 12, 5000)
    np.testing.assert_array_equal(limvds(new, old), [_limvds(a, b) for a, b in zip(new, old)])


def test_the_reverse_tail_meets_the_exponential_with_value_and_slope():
    isat, vte = 1e-14, 0.0259
    edge = -3 * vte
    below, above = junction_current(np.array([edge - 1e-12, edge + 1e-12]), isat, vte)
    assert below[0] == pytest.approx(below[1], rel=1e-9)
    assert above[0] == pytest.approx(above[1], rel=1e-9)
    # far below, the current tends to -Is: -Is (1 + (3 vte / (v e))^3)
    current, _ = junction_current(np.array([-10.0]), isat, vte)
    assert current[0] == pytest.approx(-isat * (1 + (3 * vte / (-10 * math.e)) ** 3), rel=1e-15)


def test_junction_conductance_is_the_derivative_of_the_current():
    isat, vte = 3e-15, 0.031
    v = np.concatenate([np.linspace(-2, -0.1, 40), np.linspace(-0.09, 0.8, 40)])
    v = v[np.abs(v + 3 * vte) > 1e-3]
    _, conductance = junction_current(v, isat, vte)
    numeric = derivative(lambda x: junction_current(x, isat, vte)[0], v, 1e-4)
    np.testing.assert_allclose(conductance, numeric, rtol=1e-7)


@pytest.mark.parametrize("grading", [0.33, 0.5, 0.9])
def test_depletion_charge_closed_form_derivative_and_continuity(grading):
    cj0, pb, fc = 2e-12, 0.75, 0.5
    coefficients = depletion_coefficients(pb, grading, fc)
    depcap = coefficients[0]
    assert depcap == fc * pb
    v = np.linspace(-5, 1.2, 301)
    v = v[np.abs(v - depcap) > 1e-3]
    charge, capacitance = depletion_charge(v, cj0, pb, grading, *coefficients)
    numeric = derivative(lambda x: depletion_charge(x, cj0, pb, grading, *coefficients)[0], v, 1e-4)
    np.testing.assert_allclose(capacitance, numeric, rtol=1e-8)
    reverse = v < depcap
    np.testing.assert_allclose(capacitance[reverse], cj0 * (1 - v[reverse] / pb) ** -grading, rtol=1e-13)
    q0, c0 = depletion_charge(np.array([0.0]), cj0, pb, grading, *coefficients)
    assert q0[0] == 0.0 and c0[0] == pytest.approx(cj0, rel=1e-15)
    q, c = depletion_charge(np.array([depcap - 1e-12, depcap + 1e-12]), cj0, pb, grading, *coefficients)
    assert q[0] == pytest.approx(q[1], rel=1e-9) and c[0] == pytest.approx(c[1], rel=1e-9)


def test_critical_voltage_is_where_ngspice_starts_limiting():
    vte, isat = 0.0258, 1e-14
    assert critical_voltage(vte, isat) == pytest.approx(vte * math.log(vte / (math.sqrt(2) * isat)), rel=1e-15)


def test_temperature_laws_leave_parameters_alone_at_tnom():
    for tnom in (REFTEMP, 250.0, 400.0):
        potential, capacitance = junction_at(0.7, 1e-12, 0.4, tnom=tnom, temp=tnom)
        assert potential == pytest.approx(0.7, rel=1e-12) and capacitance == pytest.approx(1e-12, rel=1e-12)
        assert saturation_current_at(1e-14, 1.3, 1.11, 3.0, tnom=tnom, temp=tnom) == 1e-14


def test_temperature_laws_against_closed_forms():
    # at REFTEMP the band gap is ngspice's 1.1150877 eV and the potential shift vanishes (to the rounding
    # of the fit): kT/q 1.5 ln(1) = 0
    assert silicon_gap(REFTEMP) == pytest.approx(1.1150877, abs=1e-7)
    assert abs(potential_shift(REFTEMP)) < 1e-7
    # IS(T) = IS exp((T/TNOM - 1) EG/(N vt) + XTI/N ln(T/TNOM))
    t, tnom, n, eg, xti = 358.15, 300.15, 1.2, 1.11, 3.0
    vt = K_OVER_Q * t
    expected = 1e-14 * math.exp((t / tnom - 1) * eg / (n * vt) + xti / n * math.log(t / tnom))
    assert saturation_current_at(1e-14, n, eg, xti, tnom=tnom, temp=t) == pytest.approx(expected, rel=1e-13)
    # the potential falls about 2 mV/K for a silicon junction
    hot, _ = junction_at(0.7, 1e-12, 0.5, tnom=REFTEMP, temp=REFTEMP + 50)
    assert -2.5e-3 < (hot - 0.7) / 50 < -1.5e-3
