"""Bipolar transistor, ngspice's level 1 (Gummel-Poon): ``Qname c b e [s] model [area] [m=...]``.

Controls (columns of the voltage array): ``be`` = v(#b, #e), ``bc`` = v(#b, #c),
``bx`` = v(b, #c) (the part 1 - XCJC of CJC outside the base resistance),
``bb`` = v(b, #b) (across the base resistance), ``cs`` = v(#c, s) and ``bs`` =
v(#b, s): the substrate junction sits at the collector of a vertical device
(SUBS=1, NPN's default) and at the base of a lateral one (SUBS=-1, PNP's).
``#c``, ``#b``, ``#e`` are the internal nodes ``Q1#c``, ``Q1#b``, ``Q1#e`` of RC,
RB and RE; RC and RE are linear (``collector_conductance``,
``emitter_conductance``), RB is part of the device since it depends on the
bias.

Currents: ``ce`` (from #c to #e: ngspice's ``ic``), ``be`` (from #b to #e:
``ib``), ``bb`` (through the base resistance), and the substrate diode on
``cs`` or ``bs``. Charges: ``be`` (depletion and diffusion; it depends on vbc
too, ngspice's ``geqcb``), ``bc``, ``bx``, and the substrate's on ``cs`` or
``bs``; their states are ``v_Q1.be``, ``v_Q1.bc``, ``v_Q1.bx``, ``v_Q1.cs``,
``v_Q1.bs``.

``.op`` vectors, as ngspice 39 reports them: ``ic`` and ``ib`` are the
physical currents into the internal collector and base, except that
ngspice subtracts a lateral device's substrate diode current from ``ib``
(and adds a vertical one's to ``ie``) in n-type terms, whatever the
polarity; ``vbe``, ``vbc`` are normalised to NPN (``type * v``); ``gm``,
``gpi``, ``gmu``, ``go``, ``gx``, ``cpi``, ``cmu``, ``cbx``, ``csub``, ``cexbc`` (the B-E
transcapacitance dqbe/dvbc, which ngspice files under that name at
``.op``) and the charges ``qbe``, ``qbc``, ``qbx``, ``qsub`` are normalised; all
include M. The report's others (``gdsub``, ``p``) and those left out (``is``, ``geqcb``...), with why:
`netc.compiler.devices.op_vectors`.

Scaling is ngspice 39's, quirks included: AREA scales IS, ISE, 1/IKF, 1/IKR,
ITF, CJE and the resistances; AREAB (default AREA) scales ISC and CJC, and
also the B-C saturation current, which without IBE and IBC is the
area-scaled IS, so it grows as AREA times AREAB; AREAC (default AREA) scales
CJS.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from . import gummel_poon
from .bjt_parameters import GRADING_MAX, LATERAL, TABLE
from .compiled import kernel
from .evaluation import Branch, Evaluation, Topology, Vectors
from .gummel_poon import Column
from .junction import critical_voltage, pn_step
from .parameters import ModelParameters, stack
from .temperature import junction_at, saturation_current_at, thermal_voltage

__all__ = ["TOPOLOGY", "Bjts", "build", "evaluate", "limit", "limit_and_evaluate", "initial"]

TOPOLOGY = Topology(
    nodes=("c", "b", "e", "s", "#c", "#b", "#e"),
    controls=(
        Branch("be", "#b", "#e"),
        Branch("bc", "#b", "#c"),
        Branch("bx", "b", "#c"),
        Branch("bb", "b", "#b"),
        Branch("cs", "#c", "s"),
        Branch("bs", "#b", "s"),
    ),
    currents=(
        Branch("ce", "#c", "#e"),
        Branch("be", "#b", "#e"),
        Branch("bb", "b", "#b"),
        Branch("cs", "#c", "s"),
        Branch("bs", "#b", "s"),
    ),
    charges=(
        Branch("be", "#b", "#e"),
        Branch("bc", "#b", "#c"),
        Branch("bx", "b", "#c"),
        Branch("cs", "#c", "s"),
        Branch("bs", "#b", "s"),
    ),
)
BE, BC, BX, BB, CS, BS = range(6)  # control columns


@dataclass(frozen=True, eq=False)
class Bjts:
    """N BJT instances at their temperature: ngspice's ``BJTtemp`` results, per unit multiplier."""

    polarity: np.ndarray  #: +1 NPN, -1 PNP
    lateral: np.ndarray  #: substrate junction at the base (SUBS=-1)
    m: np.ndarray  #: multiplier
    vt: np.ndarray  #: kT/q [V]
    nf: np.ndarray
    nr: np.ndarray
    ne: np.ndarray
    nc: np.ndarray
    ns: np.ndarray
    be_saturation: np.ndarray  #: [A]
    bc_saturation: np.ndarray  #: [A]
    be_leakage: np.ndarray  #: ISE [A]
    bc_leakage: np.ndarray  #: ISC [A]
    sub_saturation: np.ndarray  #: ISS [A], 0 without
    bf: np.ndarray
    br: np.ndarray
    inv_vaf: np.ndarray  #: [1/V]
    inv_var: np.ndarray  #: [1/V]
    inv_ikf: np.ndarray  #: [1/A]
    inv_ikr: np.ndarray  #: [1/A]
    nkf: np.ndarray
    nkf_given: np.ndarray
    rb: np.ndarray  #: [Ω]
    rbm: np.ndarray  #: [Ω]
    irb: np.ndarray  #: [A]
    collector_conductance: np.ndarray  #: 1/RC [S], 0 without RC
    emitter_conductance: np.ndarray  #: 1/RE [S], 0 without RE
    tf: np.ndarray  #: [s]
    tr: np.ndarray  #: [s]
    xtf: np.ndarray
    inv_vtf: np.ndarray  #: ngspice's 1/(1.44 VTF) [1/V]
    itf: np.ndarray  #: [A]
    cje: np.ndarray  #: [F]
    vje: np.ndarray  #: [V]
    mje: np.ndarray
    be_depletion: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]
    cjc: np.ndarray  #: [F], all of it (XCJC splits it)
    vjc: np.ndarray  #: [V]
    mjc: np.ndarray
    xcjc: np.ndarray
    bc_depletion: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]
    cjs: np.ndarray  #: [F]
    vjs: np.ndarray  #: [V]
    mjs: np.ndarray
    vcrit: np.ndarray  #: [V]
    sub_vcrit: np.ndarray  #: [V]

    @cached_property
    def table(self) -> np.ndarray:
        """The parameters the kernels read, one row per instance (columns `gummel_poon.Column`), packed once."""
        fields = {name: getattr(self, name) for name in Column.__members__ if hasattr(self, name)}
        for junction in ("be", "bc"):
            parts = (f"{junction}_{part}" for part in ("depcap", "f1", "f2", "f3"))
            fields.update(zip(parts, getattr(self, f"{junction}_depletion")))
        return np.column_stack([np.asarray(fields[name], dtype=float) for name in Column.__members__])

    @property
    def internal(self) -> dict[str, np.ndarray]:
        """Which instances have each internal node (its resistance is not zero)."""
        return {"#c": self.collector_conductance != 0, "#b": self.rb != 0, "#e": self.emitter_conductance != 0}

    def __len__(self) -> int:
        return len(self.polarity)


def build(models: Sequence[ModelParameters], *, area=1.0, areab=None, areac=None, m=1.0) -> Bjts:
    """The temperature-adjusted, scaled parameters of one BJT per model (``bjttemp.c``).

    Parameters
    ----------
    models : sequence of ModelParameters
        One per instance, of kind ``Q``.
    area, areab, areac : float or array_like
        Emitter, base and collector area factors (AREAB and AREAC default to AREA).
    m : float or array_like
        Multipliers (parallel devices).
    """
    p = stack(models, "Q", TABLE)
    n = len(p)
    shape = lambda value, default: np.broadcast_to(np.asarray(default if value is None else value, float), (n,))
    area = shape(area, 1.0)
    areab, areac = shape(areab, area), shape(areac, area)
    lateral = p["SUBS"] == LATERAL
    # the B-C junction's area and the substrate junction's: ngspice swaps them for a lateral device
    base_area, substrate_area = np.where(lateral, areac, areab), np.where(lateral, areab, areac)
    dt = p.temp - p.tnom
    poly = lambda name, stem: p[name] * (1 + p[f"T{stem}1"] * dt + p[f"T{stem}2"] * dt * dt)
    vt = thermal_voltage(p.temp)
    mje, mjc, mjs = (np.minimum(poly(g, g), GRADING_MAX) for g in ("MJE", "MJC", "MJS"))
    bfactor = np.exp(np.log(p.temp / p.tnom) * p["XTB"])
    saturation = _saturation_currents(p, area, base_area, substrate_area, bfactor)
    vje, cje = junction_at(p["VJE"], p["CJE"], mje, tnom=p.tnom, temp=p.temp)
    vjc, cjc = junction_at(p["VJC"], p["CJC"], mjc, tnom=p.tnom, temp=p.temp)
    vjs, cjs = junction_at(p["VJS"], p["CJS"], mjs, tnom=p.tnom, temp=p.temp)
    xfc = np.log(1 - p["FC"])
    depletion = lambda pot, grading: (
        p["FC"] * pot,
        pot * (1 - np.exp((1 - grading) * xfc)) / (1 - grading),
        np.exp((1 + grading) * xfc),
        1 - p["FC"] * (1 + grading),
    )
    # 1/VAF, 1/IKF, ... and 1/RC, 1/RE are 0 where the parameter is (ngspice's "not given or 0")
    nonzero = lambda name, stem: np.where(p[name] != 0, poly(name, stem), np.inf)
    inverse = lambda name, stem: np.where(p.given(name), 1 / nonzero(name, stem), 0.0)
    resistance = lambda name: area / nonzero(name, name)
    with np.errstate(divide="ignore"):
        sub_vcrit = np.where(p.given("ISS"), critical_voltage(vt, saturation["sub"]), 50.0)
    return Bjts(
        polarity=p.polarity,
        lateral=lateral,
        m=np.broadcast_to(np.asarray(m, dtype=float), (n,)).copy(),
        vt=vt,
        nf=poly("NF", "NF"),
        nr=poly("NR", "NR"),
        ne=poly("NE", "NE"),
        nc=poly("NC", "NC"),
        ns=poly("NS", "NS"),
        be_saturation=saturation["be"],
        bc_saturation=saturation["bc"],
        be_leakage=saturation["be_leakage"],
        bc_leakage=saturation["bc_leakage"],
        sub_saturation=saturation["sub"],
        bf=np.where(p.given("TBF1", "TBF2"), poly("BF", "BF"), p["BF"] * bfactor),
        br=np.where(p.given("TBR1", "TBR2"), poly("BR", "BR"), p["BR"] * bfactor),
        inv_vaf=inverse("VAF", "VAF"),
        inv_var=inverse("VAR", "VAR"),
        inv_ikf=inverse("IKF", "IKF") / area,
        inv_ikr=inverse("IKR", "IKR") / area,
        nkf=p["NKF"],
        nkf_given=p.given("NKF"),
        rb=poly("RB", "RB") / area,
        rbm=poly("RBM", "RM") / area,
        irb=poly("IRB", "IRB") * area,
        collector_conductance=resistance("RC"),
        emitter_conductance=resistance("RE"),
        tf=poly("TF", "TF"),
        tr=poly("TR", "TR"),
        xtf=p["XTF"],
        inv_vtf=np.where(p["VTF"] != 0, 1 / np.where(p["VTF"] != 0, p["VTF"] * 1.44, 1.0), 0.0),
        itf=poly("ITF", "ITF") * area,
        cje=cje * area,
        vje=vje,
        mje=mje,
        be_depletion=depletion(vje, mje),
        cjc=cjc * base_area,
        vjc=vjc,
        mjc=mjc,
        xcjc=p["XCJC"],
        bc_depletion=depletion(vjc, mjc),
        cjs=cjs * substrate_area,
        vjs=vjs,
        mjs=mjs,
        vcrit=critical_voltage(vt, saturation["is"]),
        sub_vcrit=sub_vcrit,
    )


def _saturation_currents(p, area, base_area, substrate_area, bfactor) -> dict[str, np.ndarray]:
    """The saturation currents at temperature, scaled as ``bjttemp.c`` scales them.

    IS's B-C share is the area-scaled IS times the base area (ngspice 39's
    area-squared scaling) unless IBE and IBC replace IS; ISS takes the last
    temperature factor ngspice computed before it: IS's, or IBC's with IBE and IBC.
    """
    at = lambda current, emission: saturation_current_at(current, emission, p["EG"], p["XTI"], tnom=p.tnom, temp=p.temp)
    both = p.given("IBE") & p.given("IBC")
    transport = area * at(p["IS"], 1.0)
    return {
        "is": transport,
        "be": np.where(both, area * at(p["IBE"], p["NF"]), transport),
        "bc": base_area * np.where(both, at(p["IBC"], p["NR"]), transport),
        "be_leakage": area * at(p["ISE"], p["NE"]) / bfactor,
        "bc_leakage": base_area * at(p["ISC"], p["NC"]) / bfactor,
        "sub": np.where(
            p.given("ISS"),
            p["ISS"] * np.where(both, at(1.0, p["NR"]) * substrate_area, at(1.0, 1.0) * area),
            0.0,
        ),
    }


def evaluate(q: Bjts, v: np.ndarray, *, gmin: float = 1e-12) -> Evaluation:
    """Currents, charges and their derivatives at control voltages ``v`` of shape (N, 6) [V].

    Columns of ``v``: ``be``, ``bc``, ``bx``, ``bb``, ``cs``, ``bs`` (:data:`TOPOLOGY`); a
    vertical device ignores ``bs`` and a lateral one ``cs``.
    """
    v = _controls(q, v)
    outputs = _outputs(len(q))
    _evaluate_all(q.table, v, float(gmin), *outputs)
    return _evaluation(outputs)


def limit_and_evaluate(q: Bjts, v_new: np.ndarray, v_old: np.ndarray, *,
                       gmin: float = 1e-12) -> tuple[np.ndarray, np.ndarray, Evaluation]:  # fmt: skip
    """`limit`, then `evaluate` at the limited voltages, in one compiled call: ``(v, limited, evaluation)``."""
    new, old = _controls(q, v_new).copy(), _controls(q, v_old)
    limited, outputs = np.empty(len(new), dtype=np.bool_), _outputs(len(q))
    _limit_and_evaluate(q.table, new, old, float(gmin), limited, *outputs)
    return new, limited, _evaluation(outputs)


def _outputs(n: int) -> tuple[np.ndarray, ...]:
    """The arrays `_evaluate_all` fills (zeroed: it writes only the entries that can be non-zero)."""
    return (np.zeros((n, 5)), np.zeros((n, 5, 6)), np.zeros((n, 5, 6)), np.zeros((n, 5)), np.zeros((n, 5, 6)),
            np.empty((len(_VECTORS), n)))  # fmt: skip


def _evaluation(outputs: tuple[np.ndarray, ...]) -> Evaluation:
    current, conductance, small_signal, charge, capacitance, vectors = outputs
    return Evaluation(current, conductance, charge, capacitance, small_signal, Vectors(_VECTORS, vectors))


def _controls(q: Bjts, v) -> np.ndarray:
    """The (N, 6) controls ``v`` as the kernels read them, a contiguous float array; another shape raises ValueError
    (the kernels do not check bounds)."""
    v = np.ascontiguousarray(v, dtype=float)
    if v.shape != (len(q), 6):
        raise ValueError(f"{len(q)} BJTs take controls of shape ({len(q)}, 6), not {v.shape}")
    return v


#: the ``.op`` vectors, in the order `_evaluate_one` writes them
_VECTORS = ("ic", "ib", "ie", "vbe", "vbc", "gm", "gpi", "gmu", "go", "gx", "cexbc", "cpi", "cmu", "cbx", "csub",
           "qbe", "qbc", "qbx", "qsub")  # fmt: skip


@kernel
def _evaluate_one(p, v, gmin, current, conductance, small_signal, charge, capacitance, vectors):
    """One BJT (its row ``p`` of `Bjts.table`) at its controls ``v``: fills its rows of the output arrays.

    The Gummel-Poon kernels work in n-type terms; here the polarity, the
    multiplier and the substrate junction's place (``cs`` or ``bs``) turn their
    results into the topology's branches.
    """
    t, m, lateral = p[Column.polarity], p[Column.m], p[Column.lateral] != 0
    vbe, vbc, vbx, vbb = t * v[BE], t * v[BC], t * v[BX], v[BB]
    ttype = -t if lateral else t
    sub = BS if lateral else CS  # the substrate junction's control column; its current's and charge's is sub - 1
    vsub = -ttype * v[sub]
    cbe, gbe, cbc, gbc, qb, dqbdve, dqbdvc, cc, cb, gm, go, gpi, gmu = gummel_poon.currents(p, vbe, vbc, gmin)
    gx, dgx_dve, dgx_dvc = gummel_poon.base_resistance(p, cb, qb, dqbdve, dqbdvc, gpi, gmu)
    cdsub, gdsub = gummel_poon.substrate_diode(p, vsub, gmin)
    qbe, capbe, geqcb, qbc, capbc, qbx, capbx, qsub, capsub = gummel_poon.charges(
        p, cbe, gbe, cbc, gbc, qb, dqbdve, dqbdvc, vbe, vbc, vbx, vsub
    )
    current[0], current[1], current[2] = t * m * cc, t * m * cb, m * gx * vbb
    current[sub - 1] = -ttype * m * cdsub
    for jacobian in (conductance, small_signal):
        jacobian[0, BE], jacobian[0, BC] = m * (gm + go), -m * (go + gmu)
        jacobian[1, BE], jacobian[1, BC] = m * gpi, m * gmu
        jacobian[2, BB] = m * gx
    conductance[sub - 1, sub] = m * gdsub  # (ngspice's .ac leaves it out: bjtacld.c stamps only the capacitance)
    conductance[2, BE], conductance[2, BC] = m * vbb * dgx_dve * t, m * vbb * dgx_dvc * t
    charge[0], charge[1], charge[2] = t * m * qbe, t * m * qbc, t * m * qbx
    charge[sub - 1] = -ttype * m * qsub
    capacitance[0, BE], capacitance[0, BC] = m * capbe, m * geqcb
    capacitance[1, BC], capacitance[2, BX] = m * capbc, m * capbx
    capacitance[sub - 1, sub] = m * capsub
    vectors[0], vectors[1] = t * m * cc, t * m * (cb - (cdsub if lateral else 0.0))
    vectors[2] = t * m * (-cc - cb + (0.0 if lateral else cdsub))
    vectors[3], vectors[4] = vbe, vbc
    vectors[5], vectors[6], vectors[7], vectors[8], vectors[9] = m * gm, m * gpi, m * gmu, m * go, m * gx
    vectors[10], vectors[11], vectors[12], vectors[13], vectors[14] = (
        m * geqcb,
        m * capbe,
        m * capbc,
        m * capbx,
        m * capsub,
    )
    vectors[15], vectors[16], vectors[17], vectors[18] = m * qbe, m * qbc, m * qbx, m * qsub


@kernel
def _evaluate_all(table, v, gmin, current, conductance, small_signal, charge, capacitance, vectors):
    for k in range(v.shape[0]):
        _evaluate_one(table[k], v[k], gmin, current[k], conductance[k], small_signal[k], charge[k], capacitance[k],
                      vectors[:, k])  # fmt: skip


def limit(q: Bjts, v_new: np.ndarray, v_old: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """ngspice's limiting of a Newton step (both arrays (N, 6)): pnjlim on vbe, vbc and the substrate junction.

    ``bx`` and ``bb`` pass unchanged (ngspice reads them from the new iterate).

    Returns
    -------
    v : ndarray, shape (N, 6)
    limited : ndarray of bool, shape (N,)
        Where a junction's step was changed.
    """
    new, old = _controls(q, v_new).copy(), _controls(q, v_old)
    limited = np.empty(len(new), dtype=np.bool_)
    _limit_all(q.table, new, old, limited)
    return new, limited


@kernel
def _limit_one(p, new, old):
    """`pn_step` on one BJT's vbe, vbc and substrate junction, in n-type terms, in place in ``new``."""
    t, vt = p[Column.polarity], p[Column.vt]
    ttype = -t if p[Column.lateral] != 0 else t
    sub = BS if p[Column.lateral] != 0 else CS
    vbe, hit_be = pn_step(t * new[BE], t * old[BE], vt, p[Column.vcrit])
    vbc, hit_bc = pn_step(t * new[BC], t * old[BC], vt, p[Column.vcrit])
    vsub, hit_sub = pn_step(-ttype * new[sub], -ttype * old[sub], vt, p[Column.sub_vcrit])
    new[BE], new[BC], new[sub] = t * vbe, t * vbc, -ttype * vsub
    return hit_be or hit_bc or hit_sub


@kernel
def _limit_all(table, new, old, limited):
    for k in range(new.shape[0]):
        limited[k] = _limit_one(table[k], new[k], old[k])


@kernel
def _limit_and_evaluate(table, v, old, gmin, limited, current, conductance, small_signal, charge, capacitance,
                        vectors):  # fmt: skip
    """`_limit_all` in place in ``v``, then `_evaluate_all` there."""
    _limit_all(table, v, old, limited)
    _evaluate_all(table, v, gmin, current, conductance, small_signal, charge, capacitance, vectors)


def initial(q: Bjts) -> np.ndarray:
    """ngspice's first Newton guess, (N, 6): vbe at its critical voltage, everything else at 0."""
    v = np.zeros((len(q), 6))
    v[:, BE] = q.polarity * q.vcrit
    return v
