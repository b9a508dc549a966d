"""MOSFET, ngspice's level 1 (Shichman-Hodges, Meyer capacitances): ``Mname d g s b model [W= L= AD= ...]``.

Controls: ``gs`` = v(g, #s), ``ds`` = v(#d, #s), ``bs`` = v(b, #s); ``#d`` and
``#s`` are the internal nodes ``M1#d``, ``M1#s`` of RD and RS (or of RSH times
NRD, NRS), linear resistors given as ``drain_conductance``,
``source_conductance``. Currents: the channel ``ds`` (from #d to #s) and the
bulk junction diodes ``bd`` (from b to #d) and ``bs`` (from b to #s). When
vds < 0 the device runs with source and drain exchanged, as ngspice's
``mode = -1``. Charges: ``gs``, ``gd``, ``gb`` (Meyer, plus the overlap
capacitances CGSO W, CGDO W, CGBO Leff), ``bd``, ``bs`` (the bulk junctions);
states ``v_M1.gs``, ``v_M1.gd``, ``v_M1.gb``, ``v_M1.bd``, ``v_M1.bs``.

Meyer's capacitances are not derivatives of a charge: ``capacitance`` holds
them as ngspice uses them at an operating point (twice the half of
:func:`~netc.compiler.devices.meyer.half_capacitances`, plus the overlap),
and ``charge`` the capacitance times the voltage, ngspice's operating-point
value from which its transient integration starts; the bulk junction
charges are true charges.

``.op`` vectors, as ngspice 39 reports them, in n-type terms (a PMOS's
``id`` is positive when its drain current flows out of the drain): ``id``
(channel current minus the bulk-drain diode's), ``gm``, ``gds``, ``gmbs``
(also ``gmb``), ``cgs``, ``cgd``, ``cgb`` (overlap included), ``cbd``, ``cbs``,
``gbd``, ``gbs``, ``ibd``, ``ibs``, ``vgs``, ``vds``, ``vbs``; ``von`` and ``vdsat``
with the polarity's sign. The report's others (``vbd``, the charges, ``rd``, ``p``...) and those left out, with
why: `netc.compiler.devices.op_vectors`.

The equations are compiled scalar kernels for one instance
(`netc.compiler.devices.compiled`): `channel`, `bulk_diode`, `bulk_charge`,
Meyer's `~netc.compiler.devices.meyer.half_capacitances`, and `step` for
mos1load's limiting; `evaluate` and `limit` run them over the instances,
reading the parameters from `Mos1s.packed`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .compiled import kernel
from .evaluation import Branch, Evaluation, Topology, Vectors
from .junction import critical_voltage, fet_step, pn_step, vds_step
from .meyer import half_capacitances
from .mos1_parameters import TABLE, oxide_capacitance
from .parameters import ModelParameters, stack
from .temperature import REFTEMP, junction_at, potential_shift, silicon_gap, thermal_voltage

__all__ = [
    "TOPOLOGY",
    "Mos1s",
    "build",
    "evaluate",
    "limit",
    "limit_and_evaluate",
    "initial",
    "channel",
    "bulk_diode",
    "bulk_charge",
    "step",
]

TOPOLOGY = Topology(
    nodes=("d", "g", "s", "b", "#d", "#s"),
    controls=(Branch("gs", "g", "#s"), Branch("ds", "#d", "#s"), Branch("bs", "b", "#s")),
    currents=(Branch("ds", "#d", "#s"), Branch("bd", "b", "#d"), Branch("bs", "b", "#s")),
    charges=(
        Branch("gs", "g", "#s"),
        Branch("gd", "g", "#d"),
        Branch("gb", "g", "b"),
        Branch("bd", "b", "#d"),
        Branch("bs", "b", "#s"),
    ),
)
GS, DS, BS = range(3)  # control columns
_MAX_EXP_ARG = 709.0
#: the columns of `Mos1s.packed`: each junction is five (Cb, Cbsw, f2, f3, f4), the overlaps three (gs, gd, gb)
_POLARITY, _VT, _BETA, _LAMBDA, _GAMMA, _PHI, _VBI, _DRAIN_IS, _SOURCE_IS = range(9)
_DRAIN_VCRIT, _SOURCE_VCRIT, _PB, _DEPCAP, _MJ, _MJSW, _OXIDE = range(9, 16)
_DRAIN_JUNCTION, _SOURCE_JUNCTION, _OVERLAP = 16, 21, 26
#: the ``.op`` vectors, in the order of the rows the kernel writes them to
_VECTORS = ("id", "is", "ib", "ibd", "ibs", "gm", "gds", "gmbs", "gmb", "gbd", "gbs", "cgs", "cgd", "cgb", "cbd",
            "cbs", "vgs", "vds", "vbs", "von", "vdsat")  # fmt: skip
_VON = _VECTORS.index("von")


@dataclass(frozen=True, eq=False)
class Mos1s:
    """N level-1 MOSFETs at their temperature: ngspice's ``MOS1temp`` results, multiplier included."""

    polarity: np.ndarray  #: +1 NMOS, -1 PMOS
    vt: np.ndarray  #: kT/q [V]
    beta: np.ndarray  #: KP M W / Leff at temperature [A/V²]
    lam: np.ndarray  #: LAMBDA [1/V]
    gamma: np.ndarray  #: [√V]
    phi: np.ndarray  #: surface potential at temperature [V]
    vbi: np.ndarray  #: ngspice's tVbi [V], with the polarity's sign
    vto: np.ndarray  #: threshold at temperature [V], with the polarity's sign
    drain_saturation: np.ndarray  #: [A]
    source_saturation: np.ndarray  #: [A]
    drain_vcrit: np.ndarray  #: [V]
    source_vcrit: np.ndarray  #: [V]
    bulk_potential: np.ndarray  #: [V]
    depcap: np.ndarray  #: FC times the bulk potential [V]
    mj: np.ndarray
    mjsw: np.ndarray
    drain_junction: tuple[np.ndarray, ...]  #: Cbd, Cbdsw, f2d, f3d, f4d
    source_junction: tuple[np.ndarray, ...]  #: Cbs, Cbssw, f2s, f3s, f4s
    oxide: np.ndarray  #: Cox W Leff M [F]
    overlap: tuple[np.ndarray, np.ndarray, np.ndarray]  #: gate-source, gate-drain, gate-bulk [F]
    drain_conductance: np.ndarray  #: [S], 0 without
    source_conductance: np.ndarray  #: [S], 0 without

    @property
    def internal(self) -> dict[str, np.ndarray]:
        """Which instances have the internal drain and source (their resistance is not zero)."""
        return {"#d": self.drain_conductance != 0, "#s": self.source_conductance != 0}

    def __len__(self) -> int:
        return len(self.polarity)

    @cached_property
    def packed(self) -> np.ndarray:
        """What the kernels read, one contiguous (N, 29) row of floats per instance (the ``_POLARITY``... columns)."""
        columns = (self.polarity, self.vt, self.beta, self.lam, self.gamma, self.phi, self.vbi,
                   self.drain_saturation, self.source_saturation, self.drain_vcrit, self.source_vcrit,
                   self.bulk_potential, self.depcap, self.mj, self.mjsw, self.oxide, *self.drain_junction,
                   *self.source_junction, *self.overlap)  # fmt: skip
        n = len(self)
        return np.ascontiguousarray(np.column_stack([np.broadcast_to(c, (n,)) for c in columns]), dtype=float)


def build(
    models: Sequence[ModelParameters],
    *,
    width=1e-4,
    length=1e-4,
    area_drain=0.0,
    area_source=0.0,
    perimeter_drain=0.0,
    perimeter_source=0.0,
    squares_drain=1.0,
    squares_source=1.0,
    m=1.0,
) -> Mos1s:
    """The temperature-adjusted, scaled parameters of one MOSFET per model (``mos1temp.c``).

    Parameters
    ----------
    models : sequence of ModelParameters
        One per instance, of kind ``M``.
    width, length : float or array_like
        W and L: channel width and drawn length [m] (ngspice's DEFW, DEFL: 100 µm).
    area_drain, area_source : float or array_like
        AD, AS [m²] (DEFAD, DEFAS: 0).
    perimeter_drain, perimeter_source : float or array_like
        PD, PS [m].
    squares_drain, squares_source : float or array_like
        NRD, NRS: the diffusions in squares of RSH.
    m : float or array_like
        Multipliers (parallel devices).

    Raises
    ------
    ValueError
        When an effective channel length ``L - 2 LD`` is not positive.
    """
    p = stack(models, "M", TABLE)
    n, given, polarity, temp, tnom = len(p), p.given, p.polarity, p.temp, p.tnom
    shape = lambda value: np.broadcast_to(np.asarray(value, dtype=float), (n,))
    w, drawn, m = shape(width), shape(length), shape(m)
    ad, as_, pd, ps, nrd, nrs = map(
        shape, (area_drain, area_source, perimeter_drain, perimeter_source, squares_drain, squares_source)
    )
    leff = drawn - 2 * p["LD"]
    if (leff <= 0).any():
        raise ValueError("a MOSFET's effective channel length L - 2 LD is not positive")
    vt, ratio = thermal_voltage(temp), temp / tnom
    gap, gap_nom = silicon_gap(temp), silicon_gap(tnom)
    phi = (temp / REFTEMP) * (p["PHI"] - potential_shift(tnom)) / (tnom / REFTEMP) + potential_shift(temp)
    vbi = (
        p["VTO"] - polarity * p["GAMMA"] * np.sqrt(p["PHI"]) + 0.5 * (gap_nom - gap) + polarity * 0.5 * (phi - p["PHI"])
    )
    scale = np.exp(-gap / vt + gap_nom / thermal_voltage(tnom))
    saturation, density = p["IS"] * scale, p["JS"] * scale
    by_area = (density != 0) & (ad != 0) & (as_ != 0)
    drain_saturation = m * np.where(by_area, density * ad, saturation)
    source_saturation = m * np.where(by_area, density * as_, saturation)
    potential, cj = junction_at(p["PB"], p["CJ"], p["MJ"], tnom=tnom, temp=temp)
    _, cjsw = junction_at(p["PB"], p["CJSW"], p["MJSW"], tnom=tnom, temp=temp)
    _, cbd = junction_at(p["PB"], p["CBD"], p["MJ"], tnom=tnom, temp=temp)
    _, cbs = junction_at(p["PB"], p["CBS"], p["MJ"], tnom=tnom, temp=temp)
    zero_bias = lambda c_given, c, area: np.where(c_given, c * m, np.where(given("CJ"), cj * m * area, 0.0))
    sidewall = lambda perimeter: np.where(given("CJSW"), cjsw * perimeter * m, 0.0)
    junction = lambda bottom, side: _bulk_junction(bottom, side, p["FC"], p["MJ"], p["MJSW"], potential)
    cox = np.where(given("TOX") & (p["TOX"] != 0), oxide_capacitance(np.where(p["TOX"] != 0, p["TOX"], 1.0)), 0.0)
    with np.errstate(divide="ignore"):
        conductance = lambda resistance, r_given, squares: np.where(
            r_given,
            np.where(resistance != 0, m / resistance, 0.0),
            np.where(given("RSH") & (p["RSH"] != 0) & (squares != 0), m / (p["RSH"] * squares), 0.0),
        )
        drain_conductance = conductance(p["RD"], given("RD"), nrd)
        source_conductance = conductance(p["RS"], given("RS"), nrs)
    return Mos1s(
        polarity=polarity,
        vt=vt,
        beta=p["KP"] / (ratio * np.sqrt(ratio)) * m * w / leff,
        lam=p["LAMBDA"],
        gamma=p["GAMMA"],
        phi=phi,
        vbi=vbi,
        vto=vbi + polarity * p["GAMMA"] * np.sqrt(phi),
        drain_saturation=drain_saturation,
        source_saturation=source_saturation,
        drain_vcrit=critical_voltage(vt, drain_saturation),
        source_vcrit=critical_voltage(vt, source_saturation),
        bulk_potential=potential,
        depcap=p["FC"] * potential,
        mj=p["MJ"],
        mjsw=p["MJSW"],
        drain_junction=junction(zero_bias(given("CBD"), cbd, ad), sidewall(pd)),
        source_junction=junction(zero_bias(given("CBS"), cbs, as_), sidewall(ps)),
        oxide=cox * leff * m * w,
        overlap=(p["CGSO"] * m * w, p["CGDO"] * m * w, p["CGBO"] * m * leff),
        drain_conductance=drain_conductance,
        source_conductance=source_conductance,
    )


def _bulk_junction(bottom, side, fc, mj, mjsw, potential) -> tuple[np.ndarray, ...]:
    """Zero-bias bottom and sidewall capacitances and ngspice's f2, f3, f4 of their linearisation above FC PB."""
    arg = 1 - fc
    sarg, sargsw = np.exp(-mj * np.log(arg)), np.exp(-mjsw * np.log(arg))
    f2 = bottom * (1 - fc * (1 + mj)) * sarg / arg + side * (1 - fc * (1 + mjsw)) * sargsw / arg
    f3 = bottom * mj * sarg / arg / potential + side * mjsw * sargsw / arg / potential
    depcap = fc * potential
    f4 = (
        bottom * potential * (1 - arg * sarg) / (1 - mj)
        + side * potential * (1 - arg * sargsw) / (1 - mjsw)
        - f3 / 2 * (depcap * depcap)
        - depcap * f2
    )
    return bottom, side, f2, f3, f4


def evaluate(d: Mos1s, v: np.ndarray, *, gmin: float = 1e-12) -> Evaluation:
    """Currents, charges and their derivatives at control voltages ``v`` of shape (N, 3): gs, ds, bs [V].

    ``small_signal`` differs from ``conductance`` in one place: for vbs > 0
    ngspice's ``gmbs`` uses the linearised square root of its body-effect
    term where the exact derivative uses its slope. Runaway voltages give
    infinite currents, quietly.
    """
    table = d.packed
    outputs = _outputs(len(table))
    _evaluations(table, _per_instance(v, (len(table), 3)), float(gmin), *outputs, True)
    return _evaluation(outputs)


def limit_and_evaluate(d: Mos1s, v_new: np.ndarray, v_old: np.ndarray, *, von: np.ndarray,
                       gmin: float = 1e-12) -> tuple[np.ndarray, np.ndarray, Evaluation]:  # fmt: skip
    """`limit`, then `evaluate` at the limited voltages, in one compiled call: ``(v, limited, evaluation)``."""
    table = d.packed
    n = len(table)
    v, limited, outputs = np.empty((n, 3)), np.empty(n, dtype=np.bool_), _outputs(n)
    _limit_and_evaluate(table, _per_instance(v_new, (n, 3)), _per_instance(v_old, (n, 3)), _per_instance(von, (n,)),
                        float(gmin), v, limited, *outputs, True)  # fmt: skip
    return v, limited, _evaluation(outputs)


def _outputs(n: int) -> tuple[np.ndarray, ...]:
    """The arrays `_evaluations` fills: current, conductance, small_signal, charge, capacitance, vectors."""
    return (np.empty((n, 3)), np.empty((n, 3, 3)), np.empty((n, 3, 3)), np.empty((n, 5)), np.empty((n, 5, 3)),
            np.empty((len(_VECTORS), n)))  # fmt: skip


def _evaluation(outputs: tuple[np.ndarray, ...]) -> Evaluation:
    current, conductance, small_signal, charge, capacitance, vectors = outputs
    return Evaluation(current, conductance, charge, capacitance, small_signal, Vectors(_VECTORS, vectors))


def limit(d: Mos1s, v_new: np.ndarray, v_old: np.ndarray, *, von: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """ngspice's limiting of a Newton step (both arrays (N, 3)).

    fetlim on the gate voltage about the previous threshold (of vgs, or of vgd
    when the previous vds was negative), limvds on vds, pnjlim on the bulk
    junction on the source side (or the drain side when vds < 0).

    Parameters
    ----------
    von : ndarray
        The previous evaluation's ``vectors["von"]`` (ngspice's von, with the polarity's sign).

    Returns
    -------
    v : ndarray, shape (N, 3)
    limited : ndarray of bool, shape (N,)
        Where a bulk junction's step was changed (ngspice's convergence flag).
    """
    table = d.packed
    n = len(table)
    v, limited = np.empty((n, 3)), np.empty(n, dtype=np.bool_)
    _limits(table, _per_instance(v_new, (n, 3)), _per_instance(v_old, (n, 3)), _per_instance(von, (n,)), v, limited)
    return v, limited


def _per_instance(values, shape: tuple[int, ...]) -> np.ndarray:
    """``values`` as a contiguous float array of ``shape`` (a single row broadcasts to every instance)."""
    if (
        type(values) is np.ndarray
        and values.dtype == np.float64
        and values.shape == shape
        and values.flags.c_contiguous
    ):
        return values  # what Newton's method passes: nothing to convert
    values = np.asarray(values, dtype=float)
    if values.shape != shape:
        values = np.broadcast_to(values, shape)
    return np.ascontiguousarray(values)


@kernel
def channel(vgs, vds, vbs, vbi, beta, lam, gamma, phi):
    """Shichman-Hodges in the device's own orientation (vds >= 0): ngspice's cdrain, gm, gds, gmbs.

    Also returns the exact d cdrain/d vbs (it differs from ngspice's gmbs for
    vbs > 0, where ngspice linearises the body term's square root), von and
    vdsat. ``vbi`` is ngspice's tVbi times the polarity.
    """
    sqrt_phi = math.sqrt(phi)
    if vbs <= 0:
        sarg = math.sqrt(phi - vbs)
        arg = gamma / (2 * sarg) if sarg > 0 else 0.0
        slope = arg  # -d von / d vbs
    else:
        sarg = sqrt_phi - vbs / (sqrt_phi + sqrt_phi)
        if sarg < 0:
            sarg = 0.0
        arg = gamma / (2 * sarg) if sarg > 0 else 0.0
        slope = gamma / (sqrt_phi + sqrt_phi) if sarg > 0 else 0.0
    von = vbi + gamma * sarg
    vgst = vgs - von
    vdsat = 0.0 if vgst < 0 else vgst
    cdrain = gm = gds = 0.0
    if vgst > 0:
        betap = beta * (1 + lam * vds)
        if vgst <= vds:  # saturation
            cdrain = betap * vgst * vgst * 0.5
            gm = betap * vgst
            gds = lam * beta * vgst * vgst * 0.5
        else:  # triode
            cdrain = betap * vds * (vgst - 0.5 * vds)
            gm = betap * vds
            gds = betap * (vgst - vds) + lam * beta * vds * (vgst - 0.5 * vds)
    return cdrain, gm, gds, gm * arg, gm * slope, von, vdsat


@kernel
def bulk_diode(v, saturation, vt, gmin):
    """ngspice's bulk junction diode: current [A] and conductance [S], GMIN included.

    The exponential above ``-3 vt`` (its argument capped at 709, where exp
    would overflow), a constant ``-Is`` below.
    """
    if v <= -3 * vt:
        return gmin * v - saturation, gmin
    arg = v / vt
    if arg > _MAX_EXP_ARG:
        arg = _MAX_EXP_ARG
    ev = math.exp(arg)
    return saturation * (ev - 1) + gmin * v, saturation * ev / vt + gmin


@kernel
def bulk_charge(v, bottom, side, f2, f3, f4, potential, depcap, mj, mjsw):
    """A bulk junction's depletion charge [C] and capacitance [F]: bottom plus sidewall, linearised above FC PB."""
    if bottom == 0 and side == 0:
        return 0.0, 0.0
    if v < depcap:
        arg = 1 - v / potential
        log_arg = math.log(arg)
        sarg, sargsw = math.exp(-mj * log_arg), math.exp(-mjsw * log_arg)
        charge = potential * (bottom * (1 - arg * sarg) / (1 - mj) + side * (1 - arg * sargsw) / (1 - mjsw))
        return charge, bottom * sarg + side * sargsw
    return f4 + v * (f2 + v * (f3 / 2)), f2 + f3 * v


@kernel
def _conductances(jacobian, forward, gm, gds, body, gbd, gbs):
    """One instance's (3, 3) current Jacobian; ``body`` is the channel's d/d vbs in its own orientation."""
    if forward:
        jacobian[0, GS], jacobian[0, DS], jacobian[0, BS] = gm, gds, body
    else:  # the channel is -cdrain(vgd, -vds, vbd): d/dvgs = -gm, d/dvbs = -gmbs, d/dvds = gm + gds + gmbs
        jacobian[0, GS], jacobian[0, DS], jacobian[0, BS] = -gm, gm + gds + body, -body
    jacobian[1, GS], jacobian[1, DS], jacobian[1, BS] = 0.0, -gbd, gbd
    jacobian[2, GS], jacobian[2, DS], jacobian[2, BS] = 0.0, 0.0, gbs


@kernel
def _evaluations(table, v, gmin, current, conductance, small_signal, charge, capacitance, vectors, full):
    """Every instance's currents, charges, Jacobians and ``.op`` vectors, written into the given arrays;
    without ``full``, of ``small_signal`` and the vectors only ``von`` (all a transient's Newton iteration reads)."""
    for k in range(table.shape[0]):
        p = table[k]
        t = p[_POLARITY]
        vgs, vds, vbs = t * v[k, GS], t * v[k, DS], t * v[k, BS]
        vbd, vgd, vgb = vbs - vds, vgs - vds, vgs - vbs
        cbd, gbd = bulk_diode(vbd, p[_DRAIN_IS], p[_VT], gmin)
        cbs, gbs = bulk_diode(vbs, p[_SOURCE_IS], p[_VT], gmin)
        forward = vds >= 0
        vbi, beta, lam, gamma, phi = t * p[_VBI], p[_BETA], p[_LAMBDA], p[_GAMMA], p[_PHI]
        if forward:
            cdrain, gm, gds, gmbs, body, von, vdsat = channel(vgs, vds, vbs, vbi, beta, lam, gamma, phi)
            hgs, hgd, hgb = half_capacitances(vgs, vgd, von, vdsat, phi, p[_OXIDE])
        else:  # source and drain exchanged (ngspice's mode -1)
            cdrain, gm, gds, gmbs, body, von, vdsat = channel(vgd, -vds, vbd, vbi, beta, lam, gamma, phi)
            hgd, hgs, hgb = half_capacitances(vgd, vgs, von, vdsat, phi, p[_OXIDE])
        d, s = _DRAIN_JUNCTION, _SOURCE_JUNCTION
        qbd, capbd = bulk_charge(
            vbd, p[d], p[d + 1], p[d + 2], p[d + 3], p[d + 4], p[_PB], p[_DEPCAP], p[_MJ], p[_MJSW]
        )
        qbs, capbs = bulk_charge(
            vbs, p[s], p[s + 1], p[s + 2], p[s + 3], p[s + 4], p[_PB], p[_DEPCAP], p[_MJ], p[_MJSW]
        )
        capgs = 2 * hgs + p[_OVERLAP]
        capgd = 2 * hgd + p[_OVERLAP + 1]
        capgb = 2 * hgb + p[_OVERLAP + 2]
        mode = 1.0 if forward else -1.0
        current[k, 0], current[k, 1], current[k, 2] = t * mode * cdrain, t * cbd, t * cbs
        _conductances(conductance[k], forward, gm, gds, body, gbd, gbs)
        charge[k, 0], charge[k, 1], charge[k, 2] = t * (capgs * vgs), t * (capgd * vgd), t * (capgb * vgb)
        charge[k, 3], charge[k, 4] = t * qbd, t * qbs
        c = capacitance[k]  # every entry written, the zeros too (numba's slice assignment costs several times more)
        c[0, GS], c[0, DS], c[0, BS] = capgs, 0.0, 0.0
        c[1, GS], c[1, DS], c[1, BS] = capgd, -capgd, 0.0
        c[2, GS], c[2, DS], c[2, BS] = capgb, 0.0, -capgb
        c[3, GS], c[3, DS], c[3, BS] = 0.0, -capbd, capbd
        c[4, GS], c[4, DS], c[4, BS] = 0.0, 0.0, capbs
        vectors[_VON, k] = t * von
        if not full:
            continue
        _conductances(small_signal[k], forward, gm, gds, gmbs, gbd, gbs)
        cd = mode * cdrain - cbd
        for row, value in enumerate(
            (cd, -cd - (cbd + cbs), cbd + cbs, cbd, cbs, gm, gds, gmbs, gmbs, gbd, gbs, capgs, capgd, capgb, capbd,
             capbs, vgs, vds, vbs, t * von, t * vdsat)
        ):  # fmt: skip
            vectors[row, k] = value


@kernel
def step(vgs, vds, vbs, vgs_old, vds_old, vbs_old, von, vt, source_vcrit, drain_vcrit):
    """mos1load's limiting of one n-type instance's step: the voltages to evaluate at, and whether pnjlim limited."""
    vgd, vbd = vgs - vds, vbs - vds
    if vds_old >= 0:  # from a forward iterate: limit vgs, then vds
        vgs = fet_step(vgs, vgs_old, von)
        vds = vds_step(vgs - vgd, vds_old)
    else:  # from a reversed one: limit vgd, then -vds
        vgd = fet_step(vgd, vgs_old - vds_old, von)
        vds = -vds_step(-(vgs - vgd), -vds_old)
        vgs = vgd + vds
    if vds >= 0:
        vbs, limited = pn_step(vbs, vbs_old, vt, source_vcrit)
    else:
        vbd, limited = pn_step(vbd, vbs_old - vds_old, vt, drain_vcrit)
        vbs = vbd + vds
    return vgs, vds, vbs, limited


@kernel
def _limits(table, v_new, v_old, von, v, limited):
    """`step` for every instance, in and out in the polarity's terms."""
    for k in range(table.shape[0]):
        p = table[k]
        t = p[_POLARITY]
        vgs, vds, vbs, limited[k] = step(
            t * v_new[k, GS], t * v_new[k, DS], t * v_new[k, BS], t * v_old[k, GS], t * v_old[k, DS],
            t * v_old[k, BS], t * von[k], p[_VT], p[_SOURCE_VCRIT], p[_DRAIN_VCRIT],
        )  # fmt: skip
        v[k, GS], v[k, DS], v[k, BS] = t * vgs, t * vds, t * vbs


@kernel
def _limit_and_evaluate(table, v_new, v_old, von, gmin, v, limited, current, conductance, small_signal, charge,
                        capacitance, vectors, full):  # fmt: skip
    _limits(table, v_new, v_old, von, v, limited)
    _evaluations(table, v, gmin, current, conductance, small_signal, charge, capacitance, vectors, full)


def initial(d: Mos1s) -> np.ndarray:
    """ngspice's first Newton guess, (N, 3): vgs at the threshold, vds = 0, vbs = -1 (n-type terms)."""
    return d.polarity[:, None] * np.column_stack([d.polarity * d.vto, np.zeros(len(d)), -np.ones(len(d))])
