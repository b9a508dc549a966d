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
``ggd``, ``ig``, ``igd``, ``vgs``, ``vgd``. The report's others (``is``, ``p``) and those left out (``qgs``,
``qgd``: capacitances at an operating point in ngspice 39), with why: `netc.compiler.devices.op_vectors`.

The equations are written once, for one instance, as compiled scalar
kernels (`netc.compiler.devices.compiled`) that `evaluate` and `limit` loop
over the instances; `build` packs the parameters into `Jfets.table` for them.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .compiled import kernel
from .evaluation import Branch, Evaluation, Topology, Vectors
from .junction import critical_voltage, depletion, exponential, fet_step, pn_step
from .parameters import Issue, ModelParameters, Parameter, ParameterTable, stack
from .parameters import Support as S
from .temperature import junction_at, thermal_voltage

__all__ = [
    "TABLE",
    "TOPOLOGY",
    "VECTORS",
    "Jfets",
    "derive",
    "build",
    "evaluate",
    "limit",
    "limit_and_evaluate",
    "initial",
]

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
#: the ``.op`` vectors of `evaluate`, in the rows its kernel fills
VECTORS = ("id", "gm", "gds", "ggs", "ggd", "ig", "igd", "vgs", "vgd")
#: the columns of `Jfets.table`
_POLARITY, _M, _VT, _VTO, _BETA, _LAMBDA, _B, _BFAC, _IS, _VCRIT, _CGS, _CGD, _PB, _DEPCAP, _F1, _F2, _F3 = range(17)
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

    @cached_property
    def table(self) -> np.ndarray:
        """The kernels' parameters: one contiguous (N, 17) float row per instance, packed once.

        Columns: polarity, m, vt, vto, beta, lam, b, bfac, saturation, vcrit,
        cgs, cgd, potential, then the four depletion coefficients.
        """
        columns = (self.polarity, self.m, self.vt, self.vto, self.beta, self.lam, self.b, self.bfac, self.saturation)
        columns += (self.vcrit, self.cgs, self.cgd, self.potential, *self.depletion)
        return np.ascontiguousarray(np.column_stack(columns), dtype=float)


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
    outputs = _outputs(len(j))
    _evaluations(np.ascontiguousarray(v, dtype=float), j.table, gmin, *outputs)
    return _evaluation(*outputs)


def limit_and_evaluate(j: Jfets, v_new: np.ndarray, v_old: np.ndarray, *,
                       gmin: float = 1e-12) -> tuple[np.ndarray, np.ndarray, Evaluation]:  # fmt: skip
    """`limit`, then `evaluate` at the limited voltages, in one compiled call: ``(v, limited, evaluation)``."""
    v, limited, outputs = np.empty((len(j), 2)), np.empty(len(j), dtype=np.bool_), _outputs(len(j))
    _limit_and_evaluate(np.ascontiguousarray(v_new, dtype=float), np.ascontiguousarray(v_old, dtype=float), j.table,
                        float(gmin), v, limited, *outputs)  # fmt: skip
    return v, limited, _evaluation(*outputs)


def _outputs(n: int) -> tuple[np.ndarray, ...]:
    """The arrays `_evaluations` fills: current, conductance, charge, capacitance, vectors."""
    return np.empty((n, 3)), np.empty((n, 3, 2)), np.empty((n, 2)), np.empty((n, 2, 2)), np.empty((len(VECTORS), n))


def _evaluation(current, conductance, charge, capacitance, vectors) -> Evaluation:
    return Evaluation(
        current=current,
        conductance=conductance,
        charge=charge,
        capacitance=capacitance,
        small_signal=conductance,
        vectors=Vectors(VECTORS, vectors),
    )


@kernel
def _channel(vgst, vds, beta, lam, b, bfac):
    """The drain current for vds >= 0 (``jfetload.c``'s normal mode) and its partials in vgst and vds."""
    if not vgst > 0:  # cut off (a nan gate voltage too)
        return 0.0, 0.0, 0.0
    betap = beta * (1 + lam * vds)
    if vgst >= vds:  # linear region
        apart = 2 * b + 3 * bfac * (vgst - vds)
        cpart = vds * (vds * (bfac * vds - b) + vgst * apart)
        gm = betap * vds * (apart + 3 * bfac * vgst)
        return betap * cpart, gm, betap * (vgst - vds) * apart + beta * lam * cpart
    tail = vgst * bfac  # saturation
    cpart = vgst * vgst * (b + tail)
    return betap * cpart, betap * vgst * (2 * b + 3 * tail), lam * beta * cpart


@kernel
def _jfet(vgs, vgd, p, gmin):
    """One instance in n-type terms, per unit M: the channel, the gate diodes and the gate charges.

    ``p`` is the instance's row of `Jfets.table`. Returns the channel current
    and its partials in vgs and vds, each gate diode's current and
    conductance (GMIN included), and each gate junction's charge and
    capacitance.
    """
    vt, saturation = p[_VT], p[_IS]
    igs, ggs = exponential(vgs, saturation, vt)
    igd, ggd = exponential(vgd, saturation, vt)
    igs, ggs, igd, ggd = igs + gmin * vgs, ggs + gmin, igd + gmin * vgd, ggd + gmin
    vds = vgs - vgd
    beta, lam, b, bfac = p[_BETA], p[_LAMBDA], p[_B], p[_BFAC]
    if vds >= 0:
        cdrain, gm, gds = _channel(vgs - p[_VTO], vds, beta, lam, b, bfac)
    else:  # reversed, the channel is -I(vgd, -vds): the same law with source and drain exchanged
        current, dvg, dvds = _channel(vgd - p[_VTO], -vds, beta, lam, b, bfac)
        cdrain, gm, gds = -current, -dvg, dvds + dvg  # gm at fixed vds, gds at fixed vgs
    pb, depcap, f1, f2, f3 = p[_PB], p[_DEPCAP], p[_F1], p[_F2], p[_F3]
    qgs, capgs = depletion(vgs, p[_CGS], pb, 0.5, depcap, f1, f2, f3)
    qgd, capgd = depletion(vgd, p[_CGD], pb, 0.5, depcap, f1, f2, f3)
    return cdrain, gm, gds, igs, ggs, igd, ggd, qgs, capgs, qgd, capgd


@kernel
def _evaluations(v, table, gmin, current, conductance, charge, capacitance, vectors):
    for k in range(table.shape[0]):
        p = table[k]
        t, m = p[_POLARITY], p[_M]
        vgs, vgd = t * v[k, GS], t * v[k, GD]
        cdrain, gm, gds, igs, ggs, igd, ggd, qgs, capgs, qgd, capgd = _jfet(vgs, vgd, p, gmin)
        scale = t * m
        current[k, 0], current[k, 1], current[k, 2] = scale * cdrain, scale * igs, scale * igd
        conductance[k, 0, GS], conductance[k, 0, GD] = m * (gm + gds), -m * gds
        conductance[k, 1, GS], conductance[k, 1, GD] = m * ggs, 0.0
        conductance[k, 2, GS], conductance[k, 2, GD] = 0.0, m * ggd
        charge[k, 0], charge[k, 1] = scale * qgs, scale * qgd
        capacitance[k, 0, GS], capacitance[k, 0, GD] = m * capgs, 0.0
        capacitance[k, 1, GS], capacitance[k, 1, GD] = 0.0, m * capgd
        vectors[0, k], vectors[1, k], vectors[2, k] = m * (cdrain - igd), m * gm, m * gds
        vectors[3, k], vectors[4, k], vectors[5, k] = m * ggs, m * ggd, m * (igs + igd)
        vectors[6, k], vectors[7, k], vectors[8, k] = m * igd, vgs, vgd


def limit(j: Jfets, v_new: np.ndarray, v_old: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """ngspice's limiting of a Newton step (both (N, 2)): pnjlim, then fetlim about the threshold, on vgs and vgd.

    Returns
    -------
    v : ndarray, shape (N, 2)
    limited : ndarray of bool, shape (N,)
        Where pnjlim changed a step.
    """
    v, limited = np.empty((len(j), 2)), np.empty(len(j), dtype=np.bool_)
    _limits(np.ascontiguousarray(v_new, dtype=float), np.ascontiguousarray(v_old, dtype=float), j.table, v, limited)
    return v, limited


@kernel
def _limits(v_new, v_old, table, v, limited):
    for k in range(table.shape[0]):
        t, vt, vcrit, vto = table[k, _POLARITY], table[k, _VT], table[k, _VCRIT], table[k, _VTO]
        hit = False
        for c in range(2):
            old = t * v_old[k, c]
            stepped, pn_limited = pn_step(t * v_new[k, c], old, vt, vcrit)
            v[k, c] = t * fet_step(stepped, old, vto)
            hit = hit or pn_limited
        limited[k] = hit


@kernel
def _limit_and_evaluate(v_new, v_old, table, gmin, v, limited, current, conductance, charge, capacitance, vectors):
    _limits(v_new, v_old, table, v, limited)
    _evaluations(v, table, gmin, current, conductance, charge, capacitance, vectors)


def initial(j: Jfets) -> np.ndarray:
    """ngspice's first Newton guess, (N, 2): both gate junctions at -1 V (n-type terms)."""
    return -j.polarity[:, None] * np.ones((len(j), 2))
