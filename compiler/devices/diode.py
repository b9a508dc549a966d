"""Junction diode, ngspice's level 1: ``Dname a k model [area] [m=...]``.

One control voltage, the junction's ``v(#a) - v(k)`` (``#a`` is the internal
anode ``D1#a`` when RS is not zero, else the anode). The current from ``#a``
to ``k`` is the junction exponential with SPICE's reverse tail, or the
breakdown exponential below ``-BV``, divided by ``1 + sqrt(|i| / IK)`` where a
knee current is given (ngspice's high injection: IKF in forward bias, IKR below
``-3 N kT/q``), plus ngspice's GMIN in parallel; the charge is the
FC-linearised depletion charge plus ``TT`` times the diffusion current. With
ISR given, forward bias adds ngspice's recombination current (emission
coefficient NR, a generation factor of VJ and M). AREA scales IS, ISR, CJO,
IKF, IKR and 1/RS; M (parallel devices) scales those and IBV. (ngspice 39 multiplies a diode's area by M again at each new analysis
of the same circuit; netc's values are those of the first.)
``.op`` vectors: ``id``, ``gd``, ``cd`` (`evaluate`); the report's others (``vd``, ``charge``, ``p``) and
those left out (``capcur``), with why: `netc.compiler.devices.op_vectors`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .compiled import kernel
from .evaluation import Branch, Evaluation, Topology
from .junction import critical_voltage, depletion, exponential, pn_step
from .parameters import Issue, ModelParameters, Parameter, ParameterTable, stack
from .parameters import Support as S
from .temperature import junction_at, saturation_current_at, thermal_voltage

__all__ = ["TABLE", "TOPOLOGY", "Diodes", "derive", "build", "evaluate", "limit", "limit_and_evaluate", "initial"]

_SIDEWALL = "sidewall junction, used only with JSW or CJP"
_TLEVC = "used only with TLEVC=1"
_SOA = "safe-operating-area check only"
_LEVEL3 = "level 3 geometry only"
_HEAT = "self-heating, used only with the instance flag THERMAL"
_TUNNEL = "tunnelling current, used only with JTUN or JTUNSW"

TABLE = ParameterTable(
    "D",
    "diode",
    (
        Parameter("IS", 1e-14, "A", "saturation current", ("JS",)),
        Parameter("JSW", 0.0, "A", "sidewall saturation current", support=S.UNSUPPORTED, note="sidewall current"),
        Parameter("TNOM", 27.0, "°C", "parameter measurement temperature", ("TREF",)),
        Parameter("RS", 0.0, "Ω", "ohmic series resistance"),
        Parameter("TRS", 0.0, "1/K", "RS linear temperature coefficient", ("TRS1",), S.TEMPERATURE),
        Parameter("TRS2", 0.0, "1/K²", "RS quadratic temperature coefficient", support=S.TEMPERATURE),
        Parameter("N", 1.0, "", "emission coefficient"),
        Parameter("NS", 1.0, "", "sidewall emission coefficient", support=S.IGNORED, note=_SIDEWALL),
        Parameter("TT", 0.0, "s", "transit time"),
        Parameter("TTT1", 0.0, "1/K", "TT linear temperature coefficient", support=S.TEMPERATURE),
        Parameter("TTT2", 0.0, "1/K²", "TT quadratic temperature coefficient", support=S.TEMPERATURE),
        Parameter("CJO", 0.0, "F", "zero-bias junction capacitance", ("CJ0", "CJ")),
        Parameter("VJ", 1.0, "V", "junction potential", ("PB",)),
        Parameter("M", 0.5, "", "grading coefficient", ("MJ",)),
        Parameter("TM1", 0.0, "1/K", "M linear temperature coefficient", support=S.TEMPERATURE),
        Parameter("TM2", 0.0, "1/K²", "M quadratic temperature coefficient", support=S.TEMPERATURE),
        Parameter(
            "CJP", 0.0, "F", "sidewall junction capacitance", ("CJSW",), S.UNSUPPORTED, note="sidewall capacitance"
        ),
        Parameter("PHP", 1.0, "V", "sidewall junction potential", support=S.IGNORED, note=_SIDEWALL),
        Parameter("MJSW", 0.33, "", "sidewall grading coefficient", support=S.IGNORED, note=_SIDEWALL),
        Parameter("IKF", 0.0, "A", "forward knee current (high injection; none when 0)", ("IK",)),
        Parameter("IKR", 0.0, "A", "reverse knee current (none when 0)"),
        Parameter("NBV", 1.0, "", "breakdown emission coefficient (default N)"),
        Parameter("AREA", 1.0, "", "default area factor of the instances"),
        Parameter("PJ", 0.0, "", "default perimeter factor of the instances", support=S.IGNORED, note=_SIDEWALL),
        Parameter("TLEV", 0.0, "", "temperature equation selector", support=S.UNSUPPORTED, note="only TLEV=0"),
        Parameter(
            "TLEVC", 0.0, "", "capacitance temperature equation selector", support=S.UNSUPPORTED, note="only TLEVC=0"
        ),
        Parameter("EG", 1.11, "eV", "activation energy"),
        Parameter("XTI", 3.0, "", "saturation current temperature exponent"),
        Parameter("CTA", 0.0, "1/K", "area capacitance temperature coefficient", ("CTC",), S.IGNORED, note=_TLEVC),
        Parameter("CTP", 0.0, "1/K", "perimeter capacitance temperature coefficient", support=S.IGNORED, note=_TLEVC),
        Parameter(
            "TPB", 0.0, "V/K", "area junction potential temperature coefficient", ("TVJ",), S.IGNORED, note=_TLEVC
        ),
        Parameter("TPHP", 0.0, "V/K", "perimeter potential temperature coefficient", support=S.IGNORED, note=_TLEVC),
        Parameter("JTUN", 0.0, "A", "tunnelling saturation current", support=S.UNSUPPORTED, note="tunnelling current"),
        Parameter(
            "JTUNSW",
            0.0,
            "A",
            "sidewall tunnelling saturation current",
            support=S.UNSUPPORTED,
            note="tunnelling current",
        ),
        Parameter("NTUN", 30.0, "", "tunnelling emission coefficient", support=S.IGNORED, note=_TUNNEL),
        Parameter("XTITUN", 3.0, "", "tunnelling current temperature exponent", support=S.IGNORED, note=_TUNNEL),
        Parameter("KEG", 1.0, "", "EG correction factor for tunnelling", support=S.IGNORED, note=_TUNNEL),
        Parameter("KF", 0.0, "", "flicker noise coefficient", support=S.IGNORED, note="noise only"),
        Parameter("AF", 1.0, "", "flicker noise exponent", support=S.IGNORED, note="noise only"),
        Parameter("FC", 0.5, "", "forward-bias depletion capacitance coefficient"),
        Parameter("FCS", 0.5, "", "sidewall forward-bias capacitance coefficient", support=S.IGNORED, note=_SIDEWALL),
        Parameter("BV", 0.0, "V", "reverse breakdown voltage (no breakdown when not given)"),
        Parameter("IBV", 1e-3, "A", "current at the breakdown voltage", ("IB",)),
        Parameter("TCV", 0.0, "V/K", "BV temperature coefficient", support=S.TEMPERATURE),
        Parameter("ISR", 1e-14, "A", "recombination saturation current (none when not given)"),
        Parameter("NR", 1.0, "", "recombination emission coefficient"),
        *(
            Parameter(name, 1e99, unit, meaning, support=S.IGNORED, note=_SOA)
            for name, unit, meaning in (
                ("FV_MAX", "V", "maximum forward voltage"),
                ("BV_MAX", "V", "maximum reverse voltage"),
                ("ID_MAX", "A", "maximum current"),
                ("TE_MAX", "°C", "maximum temperature"),
                ("PD_MAX", "W", "maximum power dissipation"),
            )
        ),
        Parameter("RTH0", 0.0, "K/W", "self-heating thermal resistance", support=S.IGNORED, note=_HEAT),
        Parameter("CTH0", 1e-5, "J/K", "self-heating thermal capacitance", support=S.IGNORED, note=_HEAT),
        *(
            Parameter(name, default, "m", meaning, support=S.IGNORED, note=_LEVEL3)
            for name, default, meaning in (
                ("LM", 0.0, "length of the metal capacitor"),
                ("LP", 0.0, "length of the polysilicon capacitor"),
                ("WM", 0.0, "width of the metal capacitor"),
                ("WP", 0.0, "width of the polysilicon capacitor"),
                ("XOM", 1e-6, "metal-to-bulk oxide thickness"),
                ("XOI", 1e-6, "polysilicon-to-bulk oxide thickness"),
                ("XM", 0.0, "metal masking and etching bias"),
                ("XP", 0.0, "polysilicon masking and etching bias"),
            )
        ),
    ),
)

#: the junction between the internal anode and the cathode
TOPOLOGY = Topology(
    nodes=("a", "k", "#a"),
    controls=(Branch("d", "#a", "k"),),
    currents=(Branch("d", "#a", "k"),),
    charges=(Branch("d", "#a", "k"),),
)

_EPSMIN = 1e-28  # ngspice's floor of IS
_GRADING_MAX = 0.9  # ngspice's limit of the temperature-adjusted grading coefficient


def derive(values: dict[str, float], given: frozenset[str], polarity: int, *, tnom: float, temp: float) -> list[Issue]:
    """ngspice's derived defaults and checks, in place: NBV defaults to N; IS is floored at 1e-28;
    warnings where ngspice limits M or VJ."""
    issues = []
    values["IS"] = max(values["IS"], _EPSMIN)
    if "NBV" not in given:
        values["NBV"] = values["N"]
    if not values["FC"] < 1:
        issues.append(
            Issue("FC", "error", f"diode FC={values['FC']:g} must be below 1", "typical values are 0.5 or less")
        )
        return issues
    if values["M"] > _GRADING_MAX:
        issues.append(
            Issue("M", "warning", f"diode grading coefficient M={values['M']:g} is limited to 0.9 (as ngspice does)")
        )
    if values["M"] < 1 and values["FC"] * values["VJ"] > 1:
        message = (
            f"diode junction potential VJ={values['VJ']:g} is limited to 1/FC={1 / values['FC']:g} (as ngspice does)"
        )
        issues.append(Issue("VJ", "warning", message))
    return issues


#: the columns of `Diodes.table`: its fields, the depletion tuple spelt out
_COLUMNS = ("saturation", "vte", "vte_breakdown", "breakdown", "vcrit", "capacitance", "potential", "grading",
            "depcap", "f1", "f2", "f3", "transit_time", "knee_forward", "knee_reverse", "recombination",
            "vte_recombination")  # fmt: skip
_DEPLETION = ("depcap", "f1", "f2", "f3")
_IS, _VTE, _VTB, _BV, _VCRIT, _CJ, _VJ, _M, _DEPCAP, _F1, _F2, _F3, _TT, _IKF, _IKR, _ISR, _VTR = range(len(_COLUMNS))


@dataclass(frozen=True, eq=False)
class Diodes:
    """N diode instances at their temperature: ngspice's ``DIOtemp`` results, one array entry each.

    Build with :func:`build`. Currents, charges and conductances include the
    instance's area and multiplier.
    """

    saturation: np.ndarray  #: IS at temperature, times area and M [A]
    vte: np.ndarray  #: N kT/q [V]
    vte_breakdown: np.ndarray  #: NBV kT/q [V]
    breakdown: np.ndarray  #: breakdown voltage matched to IBV, +inf without BV [V]
    vcrit: np.ndarray  #: pnjlim's critical voltage [V]
    capacitance: np.ndarray  #: zero-bias depletion capacitance [F]
    potential: np.ndarray  #: junction potential [V]
    grading: np.ndarray  #: grading coefficient
    depletion: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]  #: depcap, f1, f2, f3
    transit_time: np.ndarray  #: [s]
    series_conductance: np.ndarray  #: 1/RS times area and M, 0 without RS [S]
    knee_forward: np.ndarray  #: IKF times area and M, 0 without it [A]
    knee_reverse: np.ndarray  #: IKR times area and M, 0 without it [A]
    recombination: np.ndarray  #: ISR at temperature, times area and M, 0 without ISR [A]
    vte_recombination: np.ndarray  #: NR kT/q [V]

    @cached_property
    def table(self) -> np.ndarray:
        """The parameters the kernels read, one row per instance (columns `_COLUMNS`), packed once."""
        columns = {name: getattr(self, name) for name in _COLUMNS if name not in _DEPLETION}
        columns.update(zip(_DEPLETION, self.depletion))
        return np.ascontiguousarray(np.column_stack([columns[name] for name in _COLUMNS]), dtype=float)

    @property
    def internal(self) -> dict[str, np.ndarray]:
        """Which instances have the internal anode ``#a`` (RS not zero)."""
        return {"#a": self.series_conductance != 0}

    def __len__(self) -> int:
        return len(self.saturation)


def build(models: Sequence[ModelParameters], *, area=None, m=1.0, reltol: float = 1e-3) -> Diodes:
    """The temperature-adjusted, scaled parameters of one diode per model.

    Parameters
    ----------
    models : sequence of ModelParameters
        One per instance (the same object may repeat), of kind ``D``.
    area : float or array_like, optional
        Instance area factors; default each model's AREA.
    m : float or array_like
        Instance multipliers (parallel devices).
    reltol : float
        ngspice's RELTOL, which stops its iteration that matches BV to IBV.
    """
    p = stack(models, "D", TABLE)
    n = len(models)
    area = p["AREA"] if area is None else np.broadcast_to(np.asarray(area, dtype=float), (n,))
    m = np.broadcast_to(np.asarray(m, dtype=float), (n,))
    temp, tnom = p.temp, p.tnom
    dt = temp - tnom
    vt = thermal_voltage(temp)
    vte = p["N"] * vt
    grading = np.minimum(p["M"] * (1 + p["TM1"] * dt + p["TM2"] * dt * dt), _GRADING_MAX)
    potential, capacitance = junction_at(p["VJ"], p["CJO"] * area * m, grading, tnom=tnom, temp=temp)
    saturation = m * area * saturation_current_at(p["IS"], p["N"], p["EG"], p["XTI"], tnom=tnom, temp=temp)
    xfc = np.log(1 - p["FC"])
    f1 = potential * (1 - np.exp((1 - grading) * xfc)) / (1 - grading)
    vcrit = critical_voltage(vte, saturation)
    potential = np.where(p["FC"] * potential > 1.0, 1.0 / p["FC"], potential)
    depletion = (p["FC"] * potential, f1, np.exp((1 + grading) * xfc), 1 - p["FC"] * (1 + grading))
    breakdown = _breakdown(p, m, saturation, vt, dt, reltol)
    with np.errstate(divide="ignore"):
        conductance = np.where(p["RS"] != 0, m * area / p["RS"] / (1 + p["TRS"] * dt + p["TRS2"] * dt * dt), 0.0)
    return Diodes(
        saturation=saturation,
        vte=vte,
        vte_breakdown=p["NBV"] * vt,
        breakdown=breakdown,
        vcrit=vcrit,
        capacitance=capacitance,
        potential=potential,
        grading=grading,
        depletion=depletion,
        transit_time=p["TT"] * (1 + p["TTT1"] * dt + p["TTT2"] * dt * dt),
        series_conductance=conductance,
        knee_forward=np.maximum(p["IKF"], 0.0) * area * m,
        knee_reverse=np.maximum(p["IKR"], 0.0) * area * m,
        recombination=np.where(
            p.given("ISR"),
            m * area * saturation_current_at(p["ISR"], p["NR"], p["EG"], p["XTI"], tnom=tnom, temp=temp),
            0.0,
        ),
        vte_recombination=p["NR"] * vt,
    )


def _breakdown(p, m, saturation, vt, dt, reltol) -> np.ndarray:
    """ngspice's breakdown voltage: BV shifted so the breakdown current at -BV is IBV (25 fixed-point steps at most)."""
    bv = p["BV"] - p["TCV"] * dt
    cbv = m * p["IBV"]
    nvt = p["NBV"] * vt
    floor = saturation * bv / vt
    matched = cbv < floor
    cbv = np.where(matched, floor, cbv)
    with np.errstate(invalid="ignore", divide="ignore"):
        xbv = np.where(matched, bv, bv - nvt * np.log(1 + cbv / saturation))
        active = p.given("BV") & ~matched
        for _ in range(25):
            if not active.any():
                break
            candidate = bv - nvt * np.log(cbv / saturation + 1 - xbv / vt)
            xbv = np.where(active, candidate, xbv)
            current = saturation * (np.exp((bv - xbv) / nvt) - 1 + xbv / vt)
            active &= ~(np.abs(current - cbv) <= reltol * cbv)
    return np.where(p.given("BV"), xbv, np.inf)


def evaluate(diodes: Diodes, v: np.ndarray, *, gmin: float = 1e-12) -> Evaluation:
    """Current, charge and their derivatives at junction voltages ``v`` of shape (N, 1) [V].

    ngspice's ``.op`` vectors: ``id`` (the current, GMIN's included), ``gd``
    (its conductance) and ``cd`` (the capacitance: depletion plus TT times
    ``gd``; the diffusion charge is TT times ``id``, GMIN's part included, as
    ngspice 39 has it).
    """
    vd = _junction_voltages(diodes, v)
    outputs = _outputs(len(vd))
    _evaluate_all(diodes.table, vd, float(gmin), *outputs)
    return _evaluation(*outputs)


def limit_and_evaluate(diodes: Diodes, v_new: np.ndarray, v_old: np.ndarray, *,
                       gmin: float = 1e-12) -> tuple[np.ndarray, np.ndarray, Evaluation]:  # fmt: skip
    """`limit`, then `evaluate` at the limited voltages, in one compiled call: ``(v, limited, evaluation)``."""
    new, old = _junction_voltages(diodes, v_new), _junction_voltages(diodes, v_old)
    v, limited, outputs = np.empty(len(new)), np.empty(len(new), dtype=np.bool_), _outputs(len(new))
    _limit_and_evaluate(diodes.table, new, old, float(gmin), v, limited, *outputs)
    return v[:, None], limited, _evaluation(*outputs)


def _outputs(n: int) -> tuple[np.ndarray, ...]:
    """The arrays `_evaluate_all` fills: current, conductance, charge, capacitance."""
    return np.empty(n), np.empty(n), np.empty(n), np.empty(n)


def _evaluation(total, gd, charge, capacitance) -> Evaluation:
    return Evaluation(
        current=total[:, None],
        conductance=gd[:, None, None],
        charge=charge[:, None],
        capacitance=capacitance[:, None, None],
        small_signal=gd[:, None, None],
        vectors={"id": total, "gd": gd, "cd": capacitance},
    )


def _junction_voltages(diodes: Diodes, v) -> np.ndarray:
    """The (N, 1) voltages ``v`` as the kernels read them, contiguous and 1-D; another shape raises ValueError
    (the kernels do not check bounds)."""
    v = np.asarray(v, dtype=float)
    if v.shape != (len(diodes), 1):
        raise ValueError(f"{len(diodes)} diodes take voltages of shape ({len(diodes)}, 1), not {v.shape}")
    return np.ascontiguousarray(v[:, 0])


_KNEE_FLOOR = 1e-18  # ngspice's: currents this small pass the knee unchanged [A]


@kernel
def _evaluate_one(p, vd, gmin):
    """One diode (its row ``p`` of `Diodes.table`) at ``vd``: current, conductance, charge, capacitance.

    The junction exponential with its reverse tail, or below ``-BV`` the
    breakdown exponential; then ngspice's high-injection roll-off
    ``i / (1 + sqrt(i / IK))``, IKF in the forward region (``vd >= -3 vte``) on
    currents above 1e-18 A, IKR below it on currents under -1e-18 A (breakdown
    included), whose exact derivative is ``g (1 + s/2) / (1 + s)^2`` with
    ``s = sqrt(i / IK)``; GMIN in parallel; the depletion charge plus TT times
    the current. With ISR, the forward region adds the recombination current
    (`_recombination`) before the knee.
    """
    current, conductance = exponential(vd, p[_IS], p[_VTE])
    if vd < -p[_BV]:
        evrev = math.exp(-(p[_BV] + vd) / p[_VTB])
        current, conductance = -p[_IS] * evrev, p[_IS] * evrev / p[_VTB]
    if vd >= -3 * p[_VTE] and p[_ISR] > 0:
        recombination, g_recombination = _recombination(vd, p[_ISR], p[_VTR], p[_VJ], p[_M])
        current, conductance = current + recombination, conductance + g_recombination
    if vd >= -3 * p[_VTE]:
        knee, rolled = p[_IKF], current > _KNEE_FLOOR
    else:
        knee, rolled = p[_IKR], current < -_KNEE_FLOOR
    if knee > 0 and rolled:
        s = math.sqrt(abs(current) / knee)
        current, conductance = current / (1 + s), conductance * (1 + 0.5 * s) / ((1 + s) * (1 + s))
    charge, capacitance = depletion(vd, p[_CJ], p[_VJ], p[_M], p[_DEPCAP], p[_F1], p[_F2], p[_F3])
    total, gd = current + gmin * vd, conductance + gmin
    return total, gd, charge + p[_TT] * total, capacitance + p[_TT] * gd


@kernel
def _recombination(vd, saturation, vte, potential, grading):
    """ngspice 39's recombination current ``ISR (exp(vd / (NR vt)) - 1) f`` in forward bias, with its conductance.

    The generation factor ``f = ((1 - vd/VJ)^2 + 0.005)^(M/2)`` makes it fall
    off where the depletion region narrows. The conductance is ngspice's, not
    the current's derivative: ngspice multiplies the factor's derivative by the
    current after the factor (so by ``f`` twice) and leaves out its ``1/VJ``.
    netc takes it as it is, for Newton and for the small-signal model alike, so
    that ``gd``, ``cd`` and every ``.ac`` response are ngspice's (the operating
    point, where the current alone decides, is exact either way).
    """
    rising = math.exp(vd / vte)
    across = 1 - vd / potential
    t1 = across * across + 0.005
    factor = t1 ** (grading / 2)
    current = saturation * (rising - 1) * factor
    conductance = saturation * rising / vte * factor - current * grading * across * t1 ** (grading / 2 - 1)
    return current, conductance


@kernel
def _evaluate_all(table, vd, gmin, total, gd, charge, capacitance):
    for k in range(vd.size):
        total[k], gd[k], charge[k], capacitance[k] = _evaluate_one(table[k], vd[k], gmin)


def limit(diodes: Diodes, v_new: np.ndarray, v_old: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """ngspice's junction limiting of a Newton step from ``v_old`` to ``v_new`` (both (N, 1)).

    Near and below ``-BV`` the breakdown exponential is limited, mirrored.

    Returns
    -------
    v : ndarray, shape (N, 1)
        The voltages to evaluate at.
    limited : ndarray of bool, shape (N,)
        Where the step was changed (ngspice does not accept the iteration then).
    """
    new, old = _junction_voltages(diodes, v_new), _junction_voltages(diodes, v_old)
    v, limited = np.empty(len(new)), np.empty(len(new), dtype=np.bool_)
    _limit_all(diodes.table, new, old, v, limited)
    return v[:, None], limited


@kernel
def _limit_one(p, new, old):
    """`pn_step` on one diode's step, mirrored about ``-BV`` below ``min(0, -BV + 10 NBV vt)``."""
    if new < min(0.0, -p[_BV] + 10 * p[_VTB]):
        bv = p[_BV] if math.isfinite(p[_BV]) else 0.0
        v, limited = pn_step(-(new + bv), -(old + bv), p[_VTB], p[_VCRIT])
        return -(v + bv), limited
    return pn_step(new, old, p[_VTE], p[_VCRIT])


@kernel
def _limit_all(table, new, old, v, limited):
    for k in range(new.size):
        v[k], limited[k] = _limit_one(table[k], new[k], old[k])


@kernel
def _limit_and_evaluate(table, new, old, gmin, v, limited, total, gd, charge, capacitance):
    _limit_all(table, new, old, v, limited)
    _evaluate_all(table, v, gmin, total, gd, charge, capacitance)


def initial(diodes: Diodes) -> np.ndarray:
    """ngspice's first Newton guess, (N, 1): every junction at its critical voltage."""
    return diodes.vcrit[:, None].copy()
