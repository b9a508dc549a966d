"""The Gummel-Poon equations of ngspice's level-1 BJT, for one instance, on n-type-normalised junction voltages.

Compiled scalar kernels (`netc.compiler.devices.compiled`) that
:mod:`netc.compiler.devices.bjt` calls once per instance; each returns its
values with their exact partial derivatives with respect to ``vbe`` and
``vbc``, per unit multiplier, and reads the instance's parameters from its
row ``p`` of the packed table whose columns `Column` names. The names follow
ngspice's ``bjtload.c``: ``cbe``/``gbe`` the forward diode, ``cben`` the B-E
leakage, ``qb`` the normalised base charge, ``cc``/``cb`` the collector and
base currents, and the small-signal ``gm``, ``go``, ``gpi``, ``gmu``, ``gx``
ngspice reports.

References
----------
H. K. Gummel and H. C. Poon, "An integral charge control model of bipolar
transistors", Bell System Technical Journal 49(5), 1970.
"""

from __future__ import annotations

import enum
import math

from .compiled import kernel
from .junction import E, depletion, exponential

__all__ = ["Column", "currents", "base_resistance", "substrate_diode", "charges"]

#: the columns of a BJT's packed parameter row: `netc.compiler.devices.bjt.Bjts`'s fields, flags as 0/1 and the
#: depletion tuples spelt out
Column = enum.IntEnum(
    "Column",
    [
        *("polarity", "lateral", "m", "vt", "nf", "nr", "ne", "nc", "ns"),
        *("be_saturation", "bc_saturation", "be_leakage", "bc_leakage", "sub_saturation"),
        *("bf", "br", "inv_vaf", "inv_var", "inv_ikf", "inv_ikr", "nkf", "nkf_given", "rb", "rbm", "irb"),
        *("tf", "tr", "xtf", "inv_vtf", "itf"),
        *("cje", "vje", "mje", "be_depcap", "be_f1", "be_f2", "be_f3"),
        *("cjc", "vjc", "mjc", "xcjc", "bc_depcap", "bc_f1", "bc_f2", "bc_f3"),
        *("cjs", "vjs", "mjs", "vcrit", "sub_vcrit"),
    ],
    start=0,
)
C = Column  # the short name of the kernels' many look-ups
_MAX_EXP_ARG = 709.0  # ngspice's clamp of the substrate diode's exponent


@kernel
def currents(p, vbe, vbc, gmin):
    """Transport and leakage currents, base charge, and their derivatives (``bjtload.c``).

    Returns ``(cbe, gbe, cbc, gbc, qb, dqbdve, dqbdvc, cc, cb, gm, go, gpi,
    gmu)``: the forward and reverse diodes, the base charge and its partials,
    the collector and base currents, and ``gm = d cc / d vbe - go``, ``go =
    -(d cc / d vbc) - gmu``, ``gpi = d cb / d vbe``, ``gmu = d cb / d vbc``.
    GMIN sits across each junction's leakage diode, as in ngspice.
    """
    vt = p[C.vt]
    cbe, gbe = exponential(vbe, p[C.be_saturation], vt * p[C.nf])
    cben, gben = exponential(vbe, p[C.be_leakage], vt * p[C.ne])
    cbc, gbc = exponential(vbc, p[C.bc_saturation], vt * p[C.nr])
    cbcn, gbcn = exponential(vbc, p[C.bc_leakage], vt * p[C.nc])
    cben, gben = cben + gmin * vbe, gben + gmin
    cbcn, gbcn = cbcn + gmin * vbc, gbcn + gmin
    inv_vaf, inv_var, inv_ikf, inv_ikr = p[C.inv_vaf], p[C.inv_var], p[C.inv_ikf], p[C.inv_ikr]
    q1 = 1 / (1 - inv_vaf * vbc - inv_var * vbe)
    if inv_ikf != 0 or inv_ikr != 0:  # high injection: qb = q1 (1 + (1 + 4 q2)^NKF) / 2
        arg = 1 + 4 * (inv_ikf * cbe + inv_ikr * cbc)
        if arg < 0:
            arg = 0.0
        given = p[C.nkf_given] != 0
        safe = arg if arg != 0 else 1.0
        sqarg = 1.0 if arg == 0 else (safe ** p[C.nkf] if given else math.sqrt(safe))
        # d sqarg / d q2 / 2: 1/sqarg for the square root, 2 NKF sqarg/arg for the power
        half_slope = 2 * sqarg * p[C.nkf] / safe if given else 1 / sqarg
        qb = q1 * (1 + sqarg) / 2
        dqbdve = q1 * (qb * inv_var + inv_ikf * gbe * half_slope)
        dqbdvc = q1 * (qb * inv_vaf + inv_ikr * gbc * half_slope)
    else:
        qb = q1
        dqbdve, dqbdvc = q1 * qb * inv_var, q1 * qb * inv_vaf
    bf, br = p[C.bf], p[C.br]
    cc = (cbe - cbc) / qb - cbc / br - cbcn
    cb = cbe / bf + cben + cbc / br + cbcn
    go = (gbc + (cbe - cbc) * dqbdvc / qb) / qb
    gm = (gbe - (cbe - cbc) * dqbdve / qb) / qb - go
    return cbe, gbe, cbc, gbc, qb, dqbdve, dqbdvc, cc, cb, gm, go, gbe / bf + gben, gbc / br + gbcn


@kernel
def base_resistance(p, cb, qb, dqbdve, dqbdvc, gpi, gmu):
    """ngspice's base conductance ``gx`` [S] and its partials with respect to vbe and vbc.

    Without IRB the base resistance is ``RBM + (RB - RBM)/qb``; with IRB it
    follows the base current, ``RBM + 3 (RB - RBM) (tan z - z) / (z tan² z)``
    with ``z`` from ``cb/IRB``. ngspice stamps ``gx`` as a plain conductance
    between the base and the internal base (its Newton iteration and ``.ac``
    drop the partials); the partials returned here make the Jacobian exact.
    A zero resistance gives ``gx = 0`` (no internal base node).
    """
    rbpr, irb = p[C.rbm], p[C.irb]
    rbpi = p[C.rb] - rbpr
    if irb != 0:  # R = rbpr + 3 rbpi h(z), z = z(a), a = max(cb/IRB, 1e-9)
        ratio = cb / irb
        a = 1e-9 if ratio < 1e-9 else ratio
        root = math.sqrt(1 + 14.59025 * a)
        z = (-1 + root) / 2.4317 / math.sqrt(a)
        t = math.tan(z)
        dz_da = (14.59025 * math.sqrt(a) / (2 * root) - (-1 + root) / (2 * math.sqrt(a))) / (2.4317 * a)
        da = 1 / irb if ratio > 1e-9 else 0.0
        slope = 3 * rbpi * _dh_dz(z, t) * dz_da * da
        resistance = rbpr + 3 * rbpi * ((t - z) / z / t / t)
        dr_dve, dr_dvc = slope * gpi, slope * gmu
    else:  # R = rbpr + rbpi/qb
        resistance = rbpr + rbpi / qb
        dr = -rbpi / qb**2
        dr_dve, dr_dvc = dr * dqbdve, dr * dqbdvc
    if resistance == 0:
        return 0.0, 0.0, 0.0
    gx = 1 / resistance
    return gx, -gx * gx * dr_dve, -gx * gx * dr_dvc


#: Taylor coefficients of dh/dz, h(z) = (tan z - z) / (z tan² z), in odd powers z, z³, ..., z¹¹
_DH_SERIES = (-8 / 45, -16 / 315, -16 / 1575, -32 / 18711, -11056 / 42567525, -32 / 868725)


@kernel
def _dh_dz(z, t):
    """dh/dz of the IRB base-resistance factor at ``z`` (``t = tan z``); its closed form loses z⁻² digits, so a
    series below z = 0.1."""
    if z < 0.1:
        z2, power, total = z * z, 1.0, 0.0
        for c in _DH_SERIES:
            total += c * power
            power *= z2
        return z * total
    return (t * t * z * t * t - (t - z) * (t * t + 2 * z * t * (1 + t * t))) / (z * z * t**4.0)


@kernel
def substrate_diode(p, vsub, gmin):
    """ngspice's substrate diode (ISS, NS) plus GMIN, current and conductance; GMIN alone without ISS."""
    vts, iss = p[C.vt] * p[C.ns], p[C.sub_saturation]
    if vsub <= -3 * vts:
        arg = (3 * vts / (vsub * E)) ** 3.0
        current, conductance = -iss * (1 + arg), iss * 3 * arg / vsub
    else:
        x = vsub / vts
        ev = math.exp(_MAX_EXP_ARG if x > _MAX_EXP_ARG else x)
        current, conductance = iss * (ev - 1), iss * ev / vts
    return current + gmin * vsub, conductance + gmin


@kernel
def charges(p, cbe, gbe, cbc, gbc, qb, dqbdve, dqbdvc, vbe, vbc, vbx, vsub):
    """Junction and diffusion charges with their derivatives (``bjtload.c``'s charge storage).

    Returns ``(qbe, capbe, geqcb, qbc, capbc, qbx, capbx, qsub, capsub)``:
    ``qbe`` depends on vbe (``capbe``) and on vbc through the base charge and
    VTF (``geqcb``, ngspice's B-E transcapacitance); the others on their own
    junction voltage. For vbe <= 0 ngspice takes the diffusion charge as
    ``TF cbe``, without the base-charge and XTF factors.
    """
    tf, xtf, inv_vtf, itf = p[C.tf], p[C.xtf], p[C.inv_vtf], p[C.itf]
    if tf != 0 and vbe > 0:
        argtf = xtf * math.exp(vbc * inv_vtf if xtf != 0 else 0.0) if inv_vtf != 0 else xtf
        arg2 = argtf
        if xtf != 0 and itf != 0:
            ratio = cbe / (cbe + itf)
            argtf = argtf * ratio * ratio
            arg2 = argtf * (3 - ratio - ratio)
        cbe_q = cbe * (1 + argtf) / qb
        gbe_q = (gbe * (1 + arg2) - cbe_q * dqbdve) / qb
        geqcb = tf * (cbe * argtf * inv_vtf - cbe_q * dqbdvc) / qb
    else:
        cbe_q, gbe_q, geqcb = cbe, gbe, 0.0
    cjc, vjc, mjc, xcjc = p[C.cjc], p[C.vjc], p[C.mjc], p[C.xcjc]
    depcap, f1, f2, f3 = p[C.bc_depcap], p[C.bc_f1], p[C.bc_f2], p[C.bc_f3]
    qbe, capbe = depletion(vbe, p[C.cje], p[C.vje], p[C.mje], p[C.be_depcap], p[C.be_f1], p[C.be_f2], p[C.be_f3])
    qbc, capbc = depletion(vbc, cjc * xcjc, vjc, mjc, depcap, f1, f2, f3)
    qbx, capbx = depletion(vbx, cjc * (1 - xcjc), vjc, mjc, depcap, f1, f2, f3)
    cjs, vjs, mjs = p[C.cjs], p[C.vjs], p[C.mjs]
    if vsub < 0:
        arg = 1 - vsub / vjs
        sarg = math.exp(-mjs * math.log(arg))
        qsub, capsub = vjs * cjs * (1 - arg * sarg) / (1 - mjs), cjs * sarg
    else:
        qsub, capsub = vsub * cjs * (1 + mjs * vsub / (2 * vjs)), cjs * (1 + mjs * vsub / vjs)
    return (
        tf * cbe_q + qbe,
        tf * gbe_q + capbe,
        geqcb,
        p[C.tr] * cbc + qbc,
        p[C.tr] * gbc + capbc,
        qbx,
        capbx,
        qsub,
        capsub,
    )
