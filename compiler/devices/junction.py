"""Shared junction physics: ngspice's exponential junction, depletion charge, and Newton step limits.

Each function is a compiled scalar kernel (`netc.compiler.devices.compiled`)
that the devices' own kernels call once per instance: `exponential`,
`depletion`, `pn_step`, `fet_step`, `vds_step`. The array forms
(`junction_current`, `depletion_charge`, `pnjlim`, `fetlim`, `limvds`) run
the same kernels over numpy arrays that broadcast, one entry per instance.

The step limits follow ngspice's ``devsup.c`` (``DEVpnjlim``, ``DEVfetlim``,
``DEVlimvds``): they take the new Newton iterate and the previous one and
return the voltage the device is evaluated at; ``pnjlim`` also says where it
limited, which is where ngspice declares the iteration not converged.
"""

from __future__ import annotations

import math

import numpy as np

from .compiled import kernel

__all__ = [
    "E",
    "exponential",
    "depletion",
    "pn_step",
    "fet_step",
    "vds_step",
    "junction_current",
    "depletion_charge",
    "depletion_coefficients",
    "pnjlim",
    "fetlim",
    "limvds",
    "critical_voltage",
]

E = math.e  #: ngspice's CONSTe


@kernel
def exponential(v, saturation, vte):
    """Current [A] and conductance [S] of ngspice's junction exponential at the junction voltage ``v``.

    ``Is (exp(v/vte) - 1)`` for ``v >= -3 vte``; below, the reverse tail
    ``-Is (1 + (3 vte / (v e))^3)``, which meets it with the same value and
    slope at ``v = -3 vte`` and tends to ``-Is``. Far forward the exponential
    overflows to inf, as in ngspice; a zero ``Is`` gives zero at any voltage.
    ``vte`` is the emission coefficient times the thermal voltage [V].
    """
    if saturation == 0.0:
        return 0.0, 0.0
    if v >= -3 * vte:
        ev = math.exp(v / vte)
        return saturation * (ev - 1), saturation * ev / vte
    arg = (3 * vte / (v * E)) ** 3
    return -saturation * (1 + arg), saturation * 3 * arg / v


@kernel
def depletion(v, capacitance, potential, grading, depcap, f1, f2, f3):
    """Depletion charge [C] and capacitance [F] of a junction at ``v``, linearised above ``depcap``.

    Below ``depcap = fc * pb``: ``q = pb cj0 (1 - (1 - v/pb)^(1-m)) / (1-m)`` and
    ``c = cj0 (1 - v/pb)^-m``. From ``depcap`` on, the capacitance continues as
    the tangent line ``cj0/f2 (f3 + m v / pb)`` (SPICE's FC linearisation), and
    the charge as its integral, so both stay finite in forward bias.
    ``capacitance``, ``potential``, ``grading`` are cj0, pb and m;
    ``depcap, f1, f2, f3`` come from :func:`depletion_coefficients`.
    """
    if v < depcap:
        arg = 1 - v / potential
        sarg = math.exp(-grading * math.log(arg))
        return potential * capacitance * (1 - arg * sarg) / (1 - grading), capacitance * sarg
    czf2 = capacitance / f2
    charge = capacitance * f1 + czf2 * (
        f3 * (v - depcap) + (grading / (potential + potential)) * (v * v - depcap * depcap)
    )
    return charge, czf2 * (f3 + grading * v / potential)


@kernel
def pn_step(v_new, v_old, vt, vcrit):
    """Limit a pn-junction voltage step (ngspice's ``DEVpnjlim``): the voltage to use, and whether it was changed.

    Above ``vcrit``, a step of more than ``2 vt`` is compressed logarithmically
    (the exponential's argument grows by ``2 + ln(step/vt - 2)`` thermal
    voltages at most); a reverse step is held above ``2 v_old - 1`` (or
    ``-v_old - 1`` from forward bias).
    """
    if v_new > vcrit and abs(v_new - v_old) > vt + vt:
        if v_old > 0:
            arg = (v_new - v_old) / vt
            if arg > 0:
                return v_old + vt * (2 + math.log(arg - 2)), True
            return v_old - vt * (2 + math.log(2 - arg)), True
        return vt * math.log(v_new / vt), True
    if v_new < 0:
        floor = -v_old - 1 if v_old > 0 else 2 * v_old - 1
        if v_new < floor:
            return floor, True
    return v_new, False


@kernel
def fet_step(v_new, v_old, vto):
    """Limit a FET gate voltage step around the threshold ``vto`` (ngspice's ``DEVfetlim``)."""
    vtsthi = abs(2 * (v_old - vto)) + 2
    vtstlo = abs(v_old - vto) + 1
    vtox = vto + 3.5
    delv = v_new - v_old
    if v_old >= vto:
        if v_old >= vtox:  # on, far above threshold
            if delv <= 0:
                if v_new >= vtox:
                    if -delv > vtstlo:
                        return v_old - vtstlo
                    return v_new
                return max(v_new, vto + 2)
            if delv >= vtsthi:
                return v_old + vtsthi
            return v_new
        if delv <= 0:  # on, near threshold
            return max(v_new, vto - 0.5)
        return min(v_new, vto + 4)
    if delv <= 0:  # off
        if -delv > vtsthi:
            return v_old - vtsthi
        return v_new
    if v_new <= vto + 0.5:
        if delv > vtstlo:
            return v_old + vtstlo
        return v_new
    return vto + 0.5


@kernel
def vds_step(v_new, v_old):
    """Limit a drain-source voltage step (ngspice's ``DEVlimvds``)."""
    if v_old >= 3.5:
        if v_new > v_old:
            return min(v_new, 3 * v_old + 2)
        if v_new < 3.5:
            return max(v_new, 2.0)
        return v_new
    if v_new > v_old:
        return min(v_new, 4.0)
    return max(v_new, -0.5)


def _flat(*arrays):
    """The arguments broadcast together: their shape, and each as a contiguous 1-D float array."""
    broadcast = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in arrays))
    return broadcast[0].shape, [np.ascontiguousarray(a).ravel() for a in broadcast]


@kernel
def _exponentials(v, saturation, vte, current, conductance):
    for k in range(v.size):
        current[k], conductance[k] = exponential(v[k], saturation[k], vte[k])


@kernel
def _depletions(v, capacitance, potential, grading, depcap, f1, f2, f3, charge, derivative):
    for k in range(v.size):
        charge[k], derivative[k] = depletion(v[k], capacitance[k], potential[k], grading[k], depcap[k], f1[k],
                                             f2[k], f3[k])  # fmt: skip


@kernel
def _pn_steps(v_new, v_old, vt, vcrit, v, limited):
    for k in range(v_new.size):
        v[k], limited[k] = pn_step(v_new[k], v_old[k], vt[k], vcrit[k])


@kernel
def _fet_steps(v_new, v_old, vto, v):
    for k in range(v_new.size):
        v[k] = fet_step(v_new[k], v_old[k], vto[k])


@kernel
def _vds_steps(v_new, v_old, v):
    for k in range(v_new.size):
        v[k] = vds_step(v_new[k], v_old[k])


def junction_current(v, saturation, vte):
    """`exponential` over arrays: the current [A] and conductance [S] at each junction voltage ``v``."""
    shape, flat = _flat(v, saturation, vte)
    current, conductance = np.empty(flat[0].size), np.empty(flat[0].size)
    _exponentials(*flat, current, conductance)
    return current.reshape(shape), conductance.reshape(shape)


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
    """`depletion` over arrays: the charge [C] and capacitance [F] at each junction voltage ``v``."""
    shape, flat = _flat(v, capacitance, potential, grading, depcap, f1, f2, f3)
    charge, derivative = np.empty(flat[0].size), np.empty(flat[0].size)
    _depletions(*flat, charge, derivative)
    return charge.reshape(shape), derivative.reshape(shape)


def critical_voltage(vte, saturation):
    """``vte ln(vte / (sqrt(2) Is))`` [V]: where a junction's current curvature is largest (ngspice's vcrit)."""
    return vte * np.log(vte / (np.sqrt(2.0) * saturation))


def pnjlim(v_new, v_old, vt, vcrit):
    """`pn_step` over arrays: the limited voltages [V], and where each was changed (ngspice's ``icheck``)."""
    shape, flat = _flat(v_new, v_old, vt, vcrit)
    v, limited = np.empty(flat[0].size), np.empty(flat[0].size, dtype=np.bool_)
    _pn_steps(*flat, v, limited)
    return v.reshape(shape), limited.reshape(shape)


def fetlim(v_new, v_old, vto):
    """`fet_step` over arrays."""
    shape, flat = _flat(v_new, v_old, vto)
    v = np.empty(flat[0].size)
    _fet_steps(*flat, v)
    return v.reshape(shape)


def limvds(v_new, v_old):
    """`vds_step` over arrays."""
    shape, flat = _flat(v_new, v_old)
    v = np.empty(flat[0].size)
    _vds_steps(*flat, v)
    return v.reshape(shape)
