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
with the polarity's sign.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .evaluation import Branch, Evaluation, Topology
from .junction import critical_voltage, fetlim, limvds, pnjlim
from .meyer import half_capacitances
from .mos1_parameters import TABLE, oxide_capacitance
from .parameters import ModelParameters, stack
from .temperature import REFTEMP, junction_at, potential_shift, silicon_gap, thermal_voltage

__all__ = ["TOPOLOGY", "Mos1s", "build", "evaluate", "limit", "initial"]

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
    term where the exact derivative uses its slope.
    """
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):  # runaway voltages: inf, quietly
        return _evaluate(d, v, gmin)


def _evaluate(d: Mos1s, v: np.ndarray, gmin: float) -> Evaluation:
    v = np.asarray(v, dtype=float)
    t = d.polarity
    vgs, vds, vbs = t * v[:, GS], t * v[:, DS], t * v[:, BS]
    vbd, vgd, vgb = vbs - vds, vgs - vds, vgs - vbs
    cbd, gbd = _bulk_diode(vbd, d.drain_saturation, d.vt, gmin)
    cbs, gbs = _bulk_diode(vbs, d.source_saturation, d.vt, gmin)
    forward = vds >= 0
    channel = _channel(d, np.where(forward, vgs, vgd), np.where(forward, vds, -vds), np.where(forward, vbs, vbd))
    cdrain, gm, gds, gmbs, gmbs_exact, von, vdsat = channel
    qbd, capbd = _bulk_charge(d, vbd, d.drain_junction)
    qbs, capbs = _bulk_charge(d, vbs, d.source_junction)
    half = half_capacitances(np.where(forward, vgs, vgd), np.where(forward, vgd, vgs), von, vdsat, d.phi, d.oxide)
    capgs = 2 * np.where(forward, half[0], half[1]) + d.overlap[0]
    capgd = 2 * np.where(forward, half[1], half[0]) + d.overlap[1]
    capgb = 2 * half[2] + d.overlap[2]
    n = len(d)
    mode = np.where(forward, 1.0, -1.0)
    current = np.column_stack([t * mode * cdrain, t * cbd, t * cbs])
    conductance, small_signal = np.zeros((n, 3, 3)), np.zeros((n, 3, 3))
    for jacobian, body in ((conductance, gmbs_exact), (small_signal, gmbs)):
        # reversed, the channel is -cdrain(vgd, -vds, vbd): d/dvgs = -gm, d/dvbs = -gmbs, d/dvds = gm + gds + gmbs
        jacobian[:, 0, GS] = np.where(forward, gm, -gm)
        jacobian[:, 0, DS] = np.where(forward, gds, gm + gds + body)
        jacobian[:, 0, BS] = np.where(forward, body, -body)
        jacobian[:, 1, BS], jacobian[:, 1, DS], jacobian[:, 2, BS] = gbd, -gbd, gbs
    charge = t[:, None] * np.column_stack([capgs * vgs, capgd * vgd, capgb * vgb, qbd, qbs])
    capacitance = np.zeros((n, 5, 3))
    capacitance[:, 0, GS] = capgs
    capacitance[:, 1, GS], capacitance[:, 1, DS] = capgd, -capgd
    capacitance[:, 2, GS], capacitance[:, 2, BS] = capgb, -capgb
    capacitance[:, 3, BS], capacitance[:, 3, DS] = capbd, -capbd
    capacitance[:, 4, BS] = capbs
    cd = mode * cdrain - cbd
    vectors = {
        "id": cd,
        "is": -cd - (cbd + cbs),
        "ib": cbd + cbs,
        "ibd": cbd,
        "ibs": cbs,
        "gm": gm,
        "gds": gds,
        "gmbs": gmbs,
        "gmb": gmbs,
        "gbd": gbd,
        "gbs": gbs,
        "cgs": capgs,
        "cgd": capgd,
        "cgb": capgb,
        "cbd": capbd,
        "cbs": capbs,
        "vgs": vgs,
        "vds": vds,
        "vbs": vbs,
        "von": t * von,
        "vdsat": t * vdsat,
    }
    return Evaluation(current, conductance, charge, capacitance, small_signal, vectors)


def _channel(d: Mos1s, vgs, vds, vbs):
    """Shichman-Hodges in the device's own orientation (vds >= 0): ngspice's cdrain, gm, gds, gmbs.

    Also returns the exact d cdrain/d vbs (it differs from ngspice's gmbs for
    vbs > 0), von and vdsat.
    """
    sqrt_phi = np.sqrt(d.phi)
    reverse = vbs <= 0
    sarg = np.where(
        reverse, np.sqrt(np.where(reverse, d.phi - vbs, d.phi)), np.maximum(0.0, sqrt_phi - vbs / (sqrt_phi + sqrt_phi))
    )
    von = d.vbi * d.polarity + d.gamma * sarg
    vgst = vgs - von
    vdsat = np.maximum(vgst, 0.0)
    positive = sarg > 0
    arg = np.where(positive, d.gamma / (2 * np.where(positive, sarg, 1.0)), 0.0)
    slope = np.where(reverse, arg, np.where(positive, d.gamma / (sqrt_phi + sqrt_phi), 0.0))  # -d von / d vbs
    betap = d.beta * (1 + d.lam * vds)
    saturated = vgst <= vds
    cdrain = np.where(saturated, betap * vgst * vgst * 0.5, betap * vds * (vgst - 0.5 * vds))
    gm = np.where(saturated, betap * vgst, betap * vds)
    gds = np.where(
        saturated,
        d.lam * d.beta * vgst * vgst * 0.5,
        betap * (vgst - vds) + d.lam * d.beta * vds * (vgst - 0.5 * vds),
    )
    on = vgst > 0
    cdrain, gm, gds = (np.where(on, x, 0.0) for x in (cdrain, gm, gds))
    return cdrain, gm, gds, gm * arg, gm * slope, von, vdsat


def _bulk_diode(v, saturation, vt, gmin):
    """ngspice's bulk junction diode: exponential above -3 vt, a constant -Is (plus GMIN) below."""
    reverse = v <= -3 * vt
    ev = np.exp(np.minimum(_MAX_EXP_ARG, np.where(reverse, 0.0, v) / vt))
    current = np.where(reverse, gmin * v - saturation, saturation * (ev - 1) + gmin * v)
    return current, np.where(reverse, gmin, saturation * ev / vt + gmin)


def _bulk_charge(d: Mos1s, v, junction):
    """Bulk junction depletion charge and capacitance: bottom plus sidewall, linearised above FC PB."""
    bottom, side, f2, f3, f4 = junction
    below = v < d.depcap
    arg = 1 - np.where(below, v, 0.0) / d.bulk_potential
    sarg, sargsw = np.exp(-d.mj * np.log(arg)), np.exp(-d.mjsw * np.log(arg))
    q_below = d.bulk_potential * (bottom * (1 - arg * sarg) / (1 - d.mj) + side * (1 - arg * sargsw) / (1 - d.mjsw))
    charge = np.where(below, q_below, f4 + v * (f2 + v * (f3 / 2)))
    capacitance = np.where(below, bottom * sarg + side * sargsw, f2 + f3 * v)
    present = (bottom != 0) | (side != 0)
    return np.where(present, charge, 0.0), np.where(present, capacitance, 0.0)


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
    t = d.polarity
    vgs, vds, vbs = (t * np.asarray(v_new, dtype=float)[:, k] for k in (GS, DS, BS))
    vgs_o, vds_o, vbs_o = (t * np.asarray(v_old, dtype=float)[:, k] for k in (GS, DS, BS))
    von = t * np.asarray(von, dtype=float)
    vgd, vbd = vgs - vds, vbs - vds
    # from a forward previous iterate: limit vgs, then vds
    vgs_f = fetlim(vgs, vgs_o, von)
    vds_f = limvds(vgs_f - vgd, vds_o)
    # from a reversed one: limit vgd, then -vds
    vgd_r = fetlim(vgd, vgs_o - vds_o, von)
    vds_r = -limvds(-(vgs - vgd_r), -vds_o)
    was_forward = vds_o >= 0
    vds = np.where(was_forward, vds_f, vds_r)
    vgs = np.where(was_forward, vgs_f, vgd_r + vds_r)
    source_side, hit_source = pnjlim(vbs, vbs_o, d.vt, d.source_vcrit)
    drain_side, hit_drain = pnjlim(vbd, vbs_o - vds_o, d.vt, d.drain_vcrit)
    forward = vds >= 0
    vbs = np.where(forward, source_side, drain_side + vds)
    limited = np.where(forward, hit_source, hit_drain)
    return t[:, None] * np.column_stack([vgs, vds, vbs]), limited


def initial(d: Mos1s) -> np.ndarray:
    """ngspice's first Newton guess, (N, 3): vgs at the threshold, vds = 0, vbs = -1 (n-type terms)."""
    return d.polarity[:, None] * np.column_stack([d.polarity * d.vto, np.zeros(len(d)), -np.ones(len(d))])
