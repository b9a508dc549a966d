"""The Gummel-Poon equations of ngspice's level-1 BJT, on n-type-normalised junction voltages.

Pure functions of numpy arrays (one entry per instance), each returning
values with their exact partial derivatives with respect to ``vbe`` and
``vbc``; :mod:`netc.compiler.devices.bjt` applies polarity, the multiplier
and the topology. The names follow ngspice's ``bjtload.c``: ``cbe``/``gbe``
the forward diode, ``cben`` the B-E leakage, ``qb`` the normalised base
charge, ``cc``/``cb`` the collector and base currents, and the small-signal
``gm``, ``go``, ``gpi``, ``gmu``, ``gx`` ngspice reports.

References
----------
H. K. Gummel and H. C. Poon, "An integral charge control model of bipolar
transistors", Bell System Technical Journal 49(5), 1970.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .junction import depletion_charge, junction_current

__all__ = ["Currents", "currents", "base_resistance", "charges"]


@dataclass(frozen=True, eq=False)
class Currents:
    """The DC part of ngspice's BJT at one bias (per unit multiplier)."""

    cbe: np.ndarray  #: forward diode current IS (exp(vbe/(NF vt)) - 1)
    gbe: np.ndarray
    cbc: np.ndarray  #: reverse diode current
    gbc: np.ndarray
    qb: np.ndarray  #: normalised base charge
    dqbdve: np.ndarray
    dqbdvc: np.ndarray
    cc: np.ndarray  #: collector current, into the internal collector
    cb: np.ndarray  #: base current, into the internal base
    gm: np.ndarray  #: d cc / d vbe - go
    go: np.ndarray  #: -(d cc / d vbc) - gmu
    gpi: np.ndarray  #: d cb / d vbe
    gmu: np.ndarray  #: d cb / d vbc


def currents(q, vbe: np.ndarray, vbc: np.ndarray, *, gmin: float) -> Currents:
    """Transport and leakage currents, base charge, and their derivatives (``bjtload.c``).

    ``q`` is a :class:`~netc.compiler.devices.bjt.Bjts`; GMIN sits across each
    junction's leakage diode, as in ngspice.
    """
    cbe, gbe = junction_current(vbe, q.be_saturation, q.vt * q.nf)
    cben, gben = junction_current(vbe, q.be_leakage, q.vt * q.ne)
    cbc, gbc = junction_current(vbc, q.bc_saturation, q.vt * q.nr)
    cbcn, gbcn = junction_current(vbc, q.bc_leakage, q.vt * q.nc)
    cben, gben = cben + gmin * vbe, gben + gmin
    cbcn, gbcn = cbcn + gmin * vbc, gbcn + gmin
    q1 = 1 / (1 - q.inv_vaf * vbc - q.inv_var * vbe)
    q2 = q.inv_ikf * cbe + q.inv_ikr * cbc
    arg = np.maximum(0.0, 1 + 4 * q2)
    nkf = np.where(q.nkf_given, q.nkf, 0.5)
    safe = np.where(arg != 0, arg, 1.0)
    sqarg = np.where(arg != 0, np.where(q.nkf_given, safe**nkf, np.sqrt(safe)), 1.0)
    # d sqarg / d q2 / 2: 1/sqarg for the square root, 2 NKF sqarg/arg for the power
    half_slope = np.where(q.nkf_given, 2 * sqarg * nkf / safe, 1 / sqarg)
    rolloff = (q.inv_ikf != 0) | (q.inv_ikr != 0)
    qb = np.where(rolloff, q1 * (1 + sqarg) / 2, q1)
    dqbdve = np.where(rolloff, q1 * (qb * q.inv_var + q.inv_ikf * gbe * half_slope), q1 * qb * q.inv_var)
    dqbdvc = np.where(rolloff, q1 * (qb * q.inv_vaf + q.inv_ikr * gbc * half_slope), q1 * qb * q.inv_vaf)
    cc = (cbe - cbc) / qb - cbc / q.br - cbcn
    cb = cbe / q.bf + cben + cbc / q.br + cbcn
    go = (gbc + (cbe - cbc) * dqbdvc / qb) / qb
    gm = (gbe - (cbe - cbc) * dqbdve / qb) / qb - go
    return Currents(
        cbe, gbe, cbc, gbc, qb, dqbdve, dqbdvc, cc, cb, gm, go, gpi=gbe / q.bf + gben, gmu=gbc / q.br + gbcn
    )


def base_resistance(q, dc: Currents) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """ngspice's base conductance ``gx`` [S] and its partials with respect to vbe and vbc.

    Without IRB the base resistance is ``RBM + (RB - RBM)/qb``; with IRB it
    follows the base current, ``RBM + 3 (RB - RBM) (tan z - z) / (z tan² z)``
    with ``z`` from ``cb/IRB``. ngspice stamps ``gx`` as a plain conductance
    between the base and the internal base (its Newton iteration and ``.ac``
    drop the partials); the partials returned here make the Jacobian exact.
    A zero resistance gives ``gx = 0`` (no internal base node).
    """
    rbpr, rbpi = q.rbm, q.rb - q.rbm
    with np.errstate(divide="ignore", invalid="ignore"):
        # without IRB: R = rbpr + rbpi/qb
        r_plain = rbpr + rbpi / dc.qb
        dr_plain = -rbpi / dc.qb**2
        dr_dve_plain, dr_dvc_plain = dr_plain * dc.dqbdve, dr_plain * dc.dqbdvc
        # with IRB: R = rbpr + 3 rbpi h(z), z = z(a), a = max(cb/IRB, 1e-9)
        irb = np.where(q.irb != 0, q.irb, 1.0)
        ratio = dc.cb / irb
        a = np.maximum(ratio, 1e-9)
        root = np.sqrt(1 + 14.59025 * a)
        z = (-1 + root) / 2.4317 / np.sqrt(a)
        t = np.tan(z)
        h = (t - z) / z / t / t
        dz_da = (14.59025 * np.sqrt(a) / (2 * root) - (-1 + root) / (2 * np.sqrt(a))) / (2.4317 * a)
        dh_dz = _dh_dz(z, t)
        da = np.where(ratio > 1e-9, 1 / irb, 0.0)
        slope = 3 * rbpi * dh_dz * dz_da * da
        r_irb = rbpr + 3 * rbpi * h
    use_irb = q.irb != 0
    resistance = np.where(use_irb, r_irb, r_plain)
    dr_dve = np.where(use_irb, slope * dc.gpi, dr_dve_plain)
    dr_dvc = np.where(use_irb, slope * dc.gmu, dr_dvc_plain)
    nonzero = resistance != 0
    gx = np.where(nonzero, 1 / np.where(nonzero, resistance, 1.0), 0.0)
    return gx, np.where(nonzero, -gx * gx * dr_dve, 0.0), np.where(nonzero, -gx * gx * dr_dvc, 0.0)


#: Taylor coefficients of dh/dz, h(z) = (tan z - z) / (z tan² z), in odd powers z, z³, ..., z¹¹
_DH_SERIES = (-8 / 45, -16 / 315, -16 / 1575, -32 / 18711, -11056 / 42567525, -32 / 868725)


def _dh_dz(z: np.ndarray, t: np.ndarray) -> np.ndarray:
    """dh/dz of the IRB base-resistance factor; its closed form loses z⁻² digits, so a series below z = 0.1."""
    closed = (t * t * z * t * t - (t - z) * (t * t + 2 * z * t * (1 + t * t))) / (z * z * t**4)
    z2 = z * z
    series = z * sum(c * z2**k for k, c in enumerate(_DH_SERIES))
    return np.where(z < 0.1, series, closed)


def charges(q, dc: Currents, vbe, vbc, vbx, vsub):
    """Junction and diffusion charges with their derivatives (``bjtload.c``'s charge storage).

    Returns ``(qbe, capbe, geqcb, qbc, capbc, qbx, capbx, qsub, capsub)``:
    ``qbe`` depends on vbe (``capbe``) and on vbc through the base charge and
    VTF (``geqcb``, ngspice's B-E transcapacitance); the others on their own
    junction voltage. For vbe <= 0 ngspice takes the diffusion charge as
    ``TF cbe``, without the base-charge and XTF factors.
    """
    active = (q.tf != 0) & (vbe > 0)
    argtf = np.where(q.inv_vtf != 0, q.xtf * np.exp(np.where(q.xtf != 0, vbc * q.inv_vtf, 0.0)), q.xtf)
    arg2 = argtf
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.where(q.itf != 0, dc.cbe / (dc.cbe + q.itf), 0.0)
    high = (q.xtf != 0) & (q.itf != 0)
    argtf = np.where(high, argtf * ratio * ratio, argtf)
    arg2 = np.where(high, argtf * (3 - ratio - ratio), arg2)
    arg3 = dc.cbe * argtf * q.inv_vtf
    cbe_q = np.where(active, dc.cbe * (1 + argtf) / dc.qb, dc.cbe)
    gbe_q = np.where(active, (dc.gbe * (1 + arg2) - cbe_q * dc.dqbdve) / dc.qb, dc.gbe)
    geqcb = np.where(active, q.tf * (arg3 - cbe_q * dc.dqbdvc) / dc.qb, 0.0)
    qbe, capbe = depletion_charge(vbe, q.cje, q.vje, q.mje, *q.be_depletion)
    qbc, capbc = depletion_charge(vbc, q.cjc * q.xcjc, q.vjc, q.mjc, *q.bc_depletion)
    qbx, capbx = depletion_charge(vbx, q.cjc * (1 - q.xcjc), q.vjc, q.mjc, *q.bc_depletion)
    reverse = vsub < 0
    arg = 1 - np.where(reverse, vsub, 0.0) / q.vjs
    sarg = np.exp(-q.mjs * np.log(arg))
    qsub = np.where(
        reverse, q.vjs * q.cjs * (1 - arg * sarg) / (1 - q.mjs), vsub * q.cjs * (1 + q.mjs * vsub / (2 * q.vjs))
    )
    capsub = np.where(reverse, q.cjs * sarg, q.cjs * (1 + q.mjs * vsub / q.vjs))
    return (
        q.tf * cbe_q + qbe,
        q.tf * gbe_q + capbe,
        geqcb,
        q.tr * dc.cbc + qbc,
        q.tr * dc.gbc + capbc,
        qbx,
        capbx,
        qsub,
        capsub,
    )
