"""Junction FET, ngspice's level 1 (Shichman-Hodges with Sydney University's doping-tail B): ``Jname d g s model [area] [m=...]``.

Controls: ``gs`` = v(g, #s) and ``gd`` = v(g, #d); ``#d`` and ``#s`` are the
internal nodes ``J1#d``, ``J1#s`` of RD and RS (linear, ``drain_conductance``
and ``source_conductance``). Currents: the channel ``ds`` (from #d to #s) and
the gate diodes ``gs`` (from g to #s) and ``gd`` (from g to #d), GMIN across
each. Charges: the gate junctions' depletion charges (grading 1/2,
FC-linearised) on ``gs`` and ``gd``; states ``v_J1.gs``, ``v_J1.gd``. When
vds < 0 the channel runs with source and drain exchanged.

``.op`` vectors, as ngspice 39 reports them, in n-type terms and times M:
``id`` (channel current minus the gate-drain diode's), ``gm``, ``gds``, ``ggs``,
``ggd``, ``ig``, ``igd``, ``vgs``, ``vgd``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .evaluation import Branch, Evaluation, Topology
from .junction import critical_voltage, depletion_charge, fetlim, junction_current, pnjlim
from .parameters import Issue, ModelParameters, Parameter, ParameterTable, stack
from .parameters import Support as S
from .temperature import junction_at, thermal_voltage

__all__ = ["TABLE", "TOPOLOGY", "Jfets", "derive", "build", "evaluate", "limit", "initial"]

TABLE = ParameterTable(
    "J",
    "JFET",
    (
        Parameter("VT0", -2.0, "V", "threshold (pinch-off) voltage", ("VTO",)),
        Parameter("BETA", 1e-4, "A/V²", "transconductance parameter"),
        Parameter("LAMBDA", 0.0, "1/V", "channel-length modulation"),
        Parameter("RD", 0.0, "Ω", "drain ohmic resistance"),
        Parameter("RS", 0.0, "Ω", "source ohmic resistance"),
        Parameter("CGS", 0.0, "F", "zero-bias gate-source junction capacitance"),
        Parameter("CGD", 0.0, "F", "zero-bias gate-drain junction capacitance"),
        Parameter("PB", 1.0, "V", "gate junction potential"),
        Parameter("IS", 1e-14, "A", "gate junction saturation current"),
        Parameter("FC", 0.5, "", "forward-bias depletion capacitance coefficient"),
        Parameter("B", 1.0, "", "doping tail parameter (1: the square law)"),
        Parameter("TCV", 0.0, "V/K", "threshold temperature coefficient", support=S.TEMPERATURE),
        Parameter("VTOTC", 0.0, "V/K", "threshold temperature coefficient (replaces TCV)", support=S.TEMPERATURE),
        Parameter("BEX", 0.0, "", "BETA temperature exponent", support=S.TEMPERATURE),
        Parameter("BETATCE", 0.0, "%/K", "BETA exponential temperature coefficient", support=S.TEMPERATURE),
        Parameter("XTI", 3.0, "", "IS temperature exponent (used only when given)"),
        Parameter("EG", 1.11, "eV", "activation energy of IS"),
        Parameter("KF", 0.0, "", "flicker noise coefficient", support=S.IGNORED, note="noise only"),
        Parameter("AF", 1.0, "", "flicker noise exponent", support=S.IGNORED, note="noise only"),
        Parameter("NLEV", 2.0, "", "noise equation selector", support=S.IGNORED, note="noise only"),
        Parameter("GDSNOI", 1.0, "", "channel noise coefficient", support=S.IGNORED, note="noise only"),
        Parameter("TNOM", 27.0, "°C", "parameter measurement temperature"),
    ),
)

TOPOLOGY = Topology(
    nodes=("d", "g", "s", "#d", "#s"),
    controls=(Branch("gs", "g", "#s"), Branch("gd", "g", "#d")),
    currents=(Branch("ds", "#d", "#s"), Branch("gs", "g", "#s"), Branch("gd", "g", "#d")),
    charges=(Branch("gs", "g", "#s"), Branch("gd", "g", "#d")),
)
GS, GD = range(2)  # control columns
_FC_MAX = 0.95


def derive(values: dict[str, float], given: frozenset[str], polarity: int, *, tnom: float, temp: float) -> list[Issue]:
    """ngspice's limit of FC to 0.95, with a warning."""
    if values["FC"] > _FC_MAX:
        values["FC"] = _FC_MAX
        return [Issue("FC", "warning", "JFET FC is limited to 0.95 (as ngspice does)")]
    return []


@dataclass(frozen=True, eq=False)
class Jfets:
    """N JFET instances at their temperature: ngspice's ``JFETtemp`` results, area included, per unit M."""

    polarity: np.ndarray  #: +1 NJF, -1 PJF
    m: np.ndarray  #: multiplier
    vt: np.ndarray  #: kT/q [V]
    vto: np.ndarray  #: threshold at temperature [V]
    beta: np.ndarray  #: BETA times area at temperature [A/V²]
    lam: np.ndarray  #: [1/V]
    b: np.ndarray  #: doping tail parameter
    bfac: np.ndarray  #: (1 - B) / (PB - VTO) [1/V]
    saturation: np.ndarray  #: IS times area at temperature [A]
    vcrit: np.ndarray  #: [V]
    cgs: np.ndarray  #: [F]
    cgd: np.ndarray  #: [F]
    potential: np.ndarray  #: gate junction potential at temperature [V]
    depletion: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]  #: depcap, f1, f2, f3 (grading 1/2)
    drain_conductance: np.ndarray  #: area/RD times M [S], 0 without
    source_conductance: np.ndarray  #: area/RS times M [S], 0 without

    @property
    def internal(self) -> dict[str, np.ndarray]:
        """Which instances have the internal drain and source."""
        return {"#d": self.drain_conductance != 0, "#s": self.source_conductance != 0}

    def __len__(self) -> int:
        return len(self.polarity)


def build(models: Sequence[ModelParameters], *, area=1.0, m=1.0) -> Jfets:
    """The temperature-adjusted, scaled parameters of one JFET per model (``jfettemp.c``)."""
    p = stack(models, "J", TABLE)
    given, temp, tnom = p.given, p.temp, p.tnom
    area, m = (np.broadcast_to(np.asarray(x, dtype=float), (len(p),)) for x in (area, m))
    vt, ratio1, dt = thermal_voltage(temp), temp / tnom - 1, temp - tnom
    saturation = p["IS"] * np.exp(ratio1 * p["EG"] / vt) * np.where(given("XTI"), (ratio1 + 1) ** p["XTI"], 1.0)
    potential, cgs = junction_at(p["PB"], p["CGS"], 0.5, tnom=tnom, temp=temp)
    _, cgd = junction_at(p["PB"], p["CGD"], 0.5, tnom=tnom, temp=temp)
    xfc = np.log(1 - p["FC"])
    depletion = (p["FC"] * potential, potential * (1 - np.exp(0.5 * xfc)) / 0.5, np.exp(1.5 * xfc), 1 - p["FC"] * 1.5)
    vto = np.where(given("VTOTC"), p["VT0"] + p["VTOTC"] * dt, p["VT0"] - p["TCV"] * dt)
    beta = np.where(given("BETATCE"), p["BETA"] * 1.01 ** (p["BETATCE"] * dt), p["BETA"] * (temp / tnom) ** p["BEX"])
    with np.errstate(divide="ignore"):
        resistance = lambda name: np.where(p[name] != 0, m * area / p[name], 0.0)
        drain, source = resistance("RD"), resistance("RS")
    return Jfets(
        polarity=p.polarity,
        m=m.copy(),
        vt=vt,
        vto=vto,
        beta=beta * area,
        lam=p["LAMBDA"],
        b=p["B"],
        bfac=(1 - p["B"]) / (p["PB"] - p["VT0"]),
        saturation=saturation * area,
        vcrit=critical_voltage(vt, saturation),
        cgs=cgs * area,
        cgd=cgd * area,
        potential=potential,
        depletion=depletion,
        drain_conductance=drain,
        source_conductance=source,
    )


def evaluate(j: Jfets, v: np.ndarray, *, gmin: float = 1e-12) -> Evaluation:
    """Currents, charges and their derivatives at control voltages ``v`` of shape (N, 2): gs, gd [V]."""
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):  # runaway voltages: inf, quietly
        return _evaluate(j, v, gmin)


def _evaluate(j: Jfets, v: np.ndarray, gmin: float) -> Evaluation:
    v = np.asarray(v, dtype=float)
    t, m = j.polarity, j.m
    vgs, vgd = t * v[:, GS], t * v[:, GD]
    vds = vgs - vgd
    cgs, ggs = junction_current(vgs, j.saturation, j.vt)
    cgd, ggd = junction_current(vgd, j.saturation, j.vt)
    cgs, ggs, cgd, ggd = cgs + gmin * vgs, ggs + gmin, cgd + gmin * vgd, ggd + gmin
    forward = vds >= 0
    # reversed, the channel is -I(vgd, -vds): the same law with source and drain exchanged
    current, dvg, dvds = _channel(j, np.where(forward, vgs, vgd) - j.vto, np.where(forward, vds, -vds))
    cdrain = np.where(forward, current, -current)
    gm = np.where(forward, dvg, -dvg)  # d cdrain / d vgs at fixed vds
    gds = np.where(forward, dvds, dvds + dvg)  # d cdrain / d vds at fixed vgs
    qgs, capgs = depletion_charge(vgs, j.cgs, j.potential, 0.5, *j.depletion)
    qgd, capgd = depletion_charge(vgd, j.cgd, j.potential, 0.5, *j.depletion)
    n = len(j)
    scale = (t * m)[:, None]
    conductance = np.zeros((n, 3, 2))
    conductance[:, 0, GS], conductance[:, 0, GD] = m * (gm + gds), -m * gds
    conductance[:, 1, GS], conductance[:, 2, GD] = m * ggs, m * ggd
    capacitance = np.zeros((n, 2, 2))
    capacitance[:, 0, GS], capacitance[:, 1, GD] = m * capgs, m * capgd
    cd = cdrain - cgd
    vectors = {
        "id": m * cd,
        "gm": m * gm,
        "gds": m * gds,
        "ggs": m * ggs,
        "ggd": m * ggd,
        "ig": m * (cgs + cgd),
        "igd": m * cgd,
        "vgs": vgs,
        "vgd": vgd,
    }
    return Evaluation(
        current=scale * np.column_stack([cdrain, cgs, cgd]),
        conductance=conductance,
        charge=scale * np.column_stack([qgs, qgd]),
        capacitance=capacitance,
        small_signal=conductance,
        vectors=vectors,
    )


def _channel(j: Jfets, vgst: np.ndarray, vds: np.ndarray):
    """The drain current for vds >= 0 (``jfetload.c``'s normal mode) and its partials in vgst and vds."""
    betap = j.beta * (1 + j.lam * vds)
    linear = vgst >= vds
    # linear region
    apart = 2 * j.b + 3 * j.bfac * (vgst - vds)
    cpart_lin = vds * (vds * (j.bfac * vds - j.b) + vgst * apart)
    gm_lin = betap * vds * (apart + 3 * j.bfac * vgst)
    gds_lin = betap * (vgst - vds) * apart + j.beta * j.lam * cpart_lin
    # saturation
    tail = vgst * j.bfac
    cpart_sat = vgst * vgst * (j.b + tail)
    gm_sat = betap * vgst * (2 * j.b + 3 * tail)
    gds_sat = j.lam * j.beta * cpart_sat
    on = vgst > 0
    cdrain = np.where(on, betap * np.where(linear, cpart_lin, cpart_sat), 0.0)
    gm = np.where(on, np.where(linear, gm_lin, gm_sat), 0.0)
    gds = np.where(on, np.where(linear, gds_lin, gds_sat), 0.0)
    return cdrain, gm, gds


def limit(j: Jfets, v_new: np.ndarray, v_old: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """ngspice's limiting of a Newton step (both (N, 2)): pnjlim, then fetlim about the threshold, on vgs and vgd.

    Returns
    -------
    v : ndarray, shape (N, 2)
    limited : ndarray of bool, shape (N,)
        Where pnjlim changed a step.
    """
    t = j.polarity
    new, old = t[:, None] * np.asarray(v_new, dtype=float), t[:, None] * np.asarray(v_old, dtype=float)
    vgs, hit_gs = pnjlim(new[:, GS], old[:, GS], j.vt, j.vcrit)
    vgd, hit_gd = pnjlim(new[:, GD], old[:, GD], j.vt, j.vcrit)
    vgs, vgd = fetlim(vgs, old[:, GS], j.vto), fetlim(vgd, old[:, GD], j.vto)
    return t[:, None] * np.column_stack([vgs, vgd]), hit_gs | hit_gd


def initial(j: Jfets) -> np.ndarray:
    """ngspice's first Newton guess, (N, 2): both gate junctions at -1 V (n-type terms)."""
    return -j.polarity[:, None] * np.ones((len(j), 2))
