"""Shared junction physics: ngspice's exponential junction, depletion charge, and Newton step limits.

Every function is vectorised: arguments broadcast as numpy arrays, one entry
per device instance, with no Python loop. Branches are chosen per entry with
``np.where``; the formulas of a branch that is not taken are evaluated at a
harmless stand-in, so no warning comes from an entry that does not use them.

The step limits follow ngspice's ``devsup.c`` (``DEVpnjlim``, ``DEVfetlim``,
``DEVlimvds``): they take the new Newton iterate and the previous one and
return the voltage the device is evaluated at; ``pnjlim`` also says where it
limited, which is where ngspice declares the iteration not converged.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "E",
    "junction_current",
    "depletion_coefficients",
    "depletion_charge",
    "pnjlim",
    "fetlim",
    "limvds",
    "critical_voltage",
]

E = np.e  #: ngspice's CONSTe


def junction_current(v, saturation, vte):
    """Current [A] and conductance [S] of ngspice's junction exponential.

    ``Is (exp(v/vte) - 1)`` for ``v >= -3 vte``; below, the reverse tail
    ``-Is (1 + (3 vte / (v e))^3)``, which meets it with the same value and
    slope at ``v = -3 vte`` and tends to ``-Is``. Far forward the exponential
    overflows to inf, as in ngspice; a zero ``Is`` gives zero at any voltage.

    Parameters
    ----------
    v : ndarray
        Junction voltage [V].
    saturation : ndarray
        Saturation current [A].
    vte : ndarray
        Emission coefficient times the thermal voltage [V].
    """
    v = np.asarray(v, dtype=float)
    forward = v >= -3 * vte
    present = saturation != 0  # a junction without saturation current carries none, at any voltage
    with np.errstate(over="ignore", invalid="ignore"):
        ev = np.exp(np.where(forward, v, 0.0) / vte)
        safe = np.where(forward, -1.0, v)
        arg = (3 * vte / (safe * E)) ** 3
        current = np.where(forward, saturation * (ev - 1), -saturation * (1 + arg))
        conductance = np.where(forward, saturation * ev / vte, saturation * 3 * arg / safe)
    return np.where(present, current, 0.0), np.where(present, conductance, 0.0)


def depletion_coefficients(potential, grading, fc):
    """ngspice's constants of the linearised depletion charge above ``fc * potential``.

    Returns ``(depcap, f1, f2, f3)``: the voltage ``fc * pb`` where the charge
    turns quadratic, ``pb (1 - (1-fc)^(1-m)) / (1-m)``, ``(1-fc)^(1+m)`` and
    ``1 - fc (1+m)``.
    """
    xfc = np.log(1 - fc)
    f1 = potential * (1 - np.exp((1 - grading) * xfc)) / (1 - grading)
    return fc * potential, f1, np.exp((1 + grading) * xfc), 1 - fc * (1 + grading)


def depletion_charge(v, capacitance, potential, grading, depcap, f1, f2, f3):
    """Depletion charge [C] and capacitance [F] of a junction, linearised above ``depcap``.

    Below ``depcap = fc * pb``: ``q = pb cj0 (1 - (1 - v/pb)^(1-m)) / (1-m)`` and
    ``c = cj0 (1 - v/pb)^-m``. From ``depcap`` on, the capacitance continues as
    the tangent line ``cj0/f2 (f3 + m v / pb)`` (SPICE's FC linearisation), and
    the charge as its integral, so both stay finite in forward bias.

    Parameters
    ----------
    v : ndarray
        Junction voltage [V].
    capacitance, potential, grading : ndarray
        Zero-bias capacitance cj0 [F], potential pb [V] and grading m.
    depcap, f1, f2, f3 : ndarray
        From :func:`depletion_coefficients`.
    """
    v = np.asarray(v, dtype=float)
    below = v < depcap
    arg = 1 - np.where(below, v, 0.0) / potential
    sarg = np.exp(-grading * np.log(arg))
    q_below = potential * capacitance * (1 - arg * sarg) / (1 - grading)
    czf2 = capacitance / f2
    q_above = capacitance * f1 + czf2 * (
        f3 * (v - depcap) + (grading / (potential + potential)) * (v * v - depcap * depcap)
    )
    charge = np.where(below, q_below, q_above)
    return charge, np.where(below, capacitance * sarg, czf2 * (f3 + grading * v / potential))


def critical_voltage(vte, saturation):
    """``vte ln(vte / (sqrt(2) Is))`` [V]: where a junction's current curvature is largest (ngspice's vcrit)."""
    return vte * np.log(vte / (np.sqrt(2.0) * saturation))


def pnjlim(v_new, v_old, vt, vcrit):
    """Limit a pn-junction voltage step (ngspice's ``DEVpnjlim``).

    Above ``vcrit``, a step of more than ``2 vt`` is compressed logarithmically
    (the exponential's argument grows by ``2 + ln(step/vt - 2)`` thermal
    voltages at most); a reverse step is held above ``2 v_old - 1`` (or
    ``-v_old - 1`` from forward bias).

    Returns
    -------
    v : ndarray
        The limited voltage [V].
    limited : ndarray of bool
        Where the voltage was changed (ngspice's ``icheck``).
    """
    v_new, v_old = np.broadcast_arrays(np.asarray(v_new, dtype=float), np.asarray(v_old, dtype=float))
    forward = (v_new > vcrit) & (np.abs(v_new - v_old) > vt + vt)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):  # a runaway iterate: limited, quietly
        arg = (v_new - v_old) / vt
        up = v_old + vt * (2 + np.log(np.where(arg > 2, arg - 2, 1.0)))
        down = v_old - vt * (2 + np.log(np.where(arg <= 2, 2 - arg, 1.0)))
        fresh = vt * np.log(np.where(v_new > 0, v_new, 1.0) / vt)
    from_forward = np.where(arg > 0, up, down)
    limited_forward = np.where(v_old > 0, from_forward, fresh)
    floor = np.where(v_old > 0, -v_old - 1, 2 * v_old - 1)
    reverse = ~forward & (v_new < 0) & (v_new < floor)
    v = np.where(forward, limited_forward, np.where(reverse, floor, v_new))
    return v, forward | reverse


def fetlim(v_new, v_old, vto):
    """Limit a FET gate voltage step around the threshold ``vto`` (ngspice's ``DEVfetlim``)."""
    v_new, v_old = np.broadcast_arrays(np.asarray(v_new, dtype=float), np.asarray(v_old, dtype=float))
    vtsthi = np.abs(2 * (v_old - vto)) + 2
    vtstlo = np.abs(v_old - vto) + 1
    vtox = vto + 3.5
    delv = v_new - v_old
    # on, far above threshold
    going_off = np.where(v_new >= vtox, np.where(-delv > vtstlo, v_old - vtstlo, v_new), np.maximum(v_new, vto + 2))
    staying_on = np.where(delv >= vtsthi, v_old + vtsthi, v_new)
    far_on = np.where(delv <= 0, going_off, staying_on)
    # on, near threshold
    middle = np.where(delv <= 0, np.maximum(v_new, vto - 0.5), np.minimum(v_new, vto + 4))
    # off
    falling = np.where(-delv > vtsthi, v_old - vtsthi, v_new)
    rising = np.where(v_new <= vto + 0.5, np.where(delv > vtstlo, v_old + vtstlo, v_new), vto + 0.5)
    off = np.where(delv <= 0, falling, rising)
    return np.where(v_old >= vto, np.where(v_old >= vtox, far_on, middle), off)


def limvds(v_new, v_old):
    """Limit a drain-source voltage step (ngspice's ``DEVlimvds``)."""
    v_new, v_old = np.broadcast_arrays(np.asarray(v_new, dtype=float), np.asarray(v_old, dtype=float))
    high_up = np.minimum(v_new, 3 * v_old + 2)
    high_down = np.where(v_new < 3.5, np.maximum(v_new, 2.0), v_new)
    high = np.where(v_new > v_old, high_up, high_down)
    low = np.where(v_new > v_old, np.minimum(v_new, 4.0), np.maximum(v_new, -0.5))
    return np.where(v_old >= 3.5, high, low)
