"""The Gummel-Poon BJT's model parameters (ngspice 39, level 1) and its derived defaults."""

from __future__ import annotations

from .parameters import Issue, Parameter, ParameterTable
from .parameters import Support as S

__all__ = ["TABLE", "VERTICAL", "LATERAL", "GRADING_MAX", "derive"]

VERTICAL, LATERAL = 1, -1  #: ngspice's SUBS values: where the substrate junction sits (collector or base)

_QUASI = "quasi-saturation, used only with RCO"
_TLEVC = "used only with TLEVC=1"
_TLEV3 = "used only with TLEV=3"
_SOA = "safe-operating-area check only"


def _coefficients(*names: tuple[str, str]):
    """Linear and quadratic temperature coefficients (``TBF1``, ``TBF2``) of named parameters."""
    for stem, of in names:
        yield Parameter(f"T{stem}1", 0.0, "1/K", f"{of} linear temperature coefficient", support=S.TEMPERATURE)
        yield Parameter(f"T{stem}2", 0.0, "1/K²", f"{of} quadratic temperature coefficient", support=S.TEMPERATURE)


TABLE = ParameterTable(
    "Q",
    "BJT",
    (
        Parameter("SUBS", 1.0, "", "substrate junction at the collector (1) or the base (-1); default by type"),
        Parameter("TNOM", 27.0, "°C", "parameter measurement temperature", ("TREF",)),
        Parameter("IS", 1e-16, "A", "transport saturation current"),
        Parameter("IBE", 0.0, "A", "B-E saturation current (with IBC, replaces IS)"),
        Parameter("IBC", 0.0, "A", "B-C saturation current (with IBE, replaces IS)"),
        Parameter("BF", 100.0, "", "ideal forward beta"),
        Parameter("NF", 1.0, "", "forward emission coefficient"),
        Parameter("VAF", 0.0, "V", "forward Early voltage (infinite when 0)", ("VA",)),
        Parameter("IKF", 0.0, "A", "forward beta roll-off corner current (none when 0)", ("IK",)),
        Parameter("ISE", 0.0, "A", "B-E leakage saturation current (above 1e-4, a multiple of IS)"),
        Parameter("NE", 1.5, "", "B-E leakage emission coefficient"),
        Parameter("BR", 1.0, "", "ideal reverse beta"),
        Parameter("NR", 1.0, "", "reverse emission coefficient"),
        Parameter("VAR", 0.0, "V", "reverse Early voltage (infinite when 0)", ("VB",)),
        Parameter("IKR", 0.0, "A", "reverse beta roll-off corner current (none when 0)"),
        Parameter("ISC", 0.0, "A", "B-C leakage saturation current (above 1e-4, a multiple of IS)"),
        Parameter("NC", 2.0, "", "B-C leakage emission coefficient"),
        Parameter("RB", 0.0, "Ω", "zero-bias base resistance"),
        Parameter("IRB", 0.0, "A", "current where the base resistance is halfway to RBM"),
        Parameter("RBM", 0.0, "Ω", "minimum base resistance (default RB)"),
        Parameter("RE", 0.0, "Ω", "emitter resistance"),
        Parameter("RC", 0.0, "Ω", "collector resistance"),
        Parameter("CJE", 0.0, "F", "B-E zero-bias depletion capacitance"),
        Parameter("VJE", 0.75, "V", "B-E built-in potential", ("PE",)),
        Parameter("MJE", 0.33, "", "B-E grading coefficient", ("ME",)),
        Parameter("TF", 0.0, "s", "ideal forward transit time"),
        Parameter("XTF", 0.0, "", "coefficient of the bias dependence of TF"),
        Parameter("VTF", 0.0, "V", "VBC dependence of TF (none when 0)"),
        Parameter("ITF", 0.0, "A", "high-current dependence of TF"),
        Parameter("PTF", 0.0, "°", "excess phase at 1/(2π TF)", support=S.UNSUPPORTED, note="excess phase"),
        Parameter("CJC", 0.0, "F", "B-C zero-bias depletion capacitance"),
        Parameter("VJC", 0.75, "V", "B-C built-in potential", ("PC",)),
        Parameter("MJC", 0.33, "", "B-C grading coefficient", ("MC",)),
        Parameter("XCJC", 1.0, "", "fraction of CJC at the internal base"),
        Parameter("TR", 0.0, "s", "ideal reverse transit time"),
        Parameter("CJS", 0.0, "F", "substrate zero-bias capacitance", ("CSUB", "CCS")),
        Parameter("VJS", 0.75, "V", "substrate junction built-in potential", ("PS",)),
        Parameter("MJS", 0.0, "", "substrate junction grading coefficient", ("MS",)),
        Parameter("XTB", 0.0, "", "forward and reverse beta temperature exponent"),
        Parameter("EG", 1.11, "eV", "energy gap of the IS temperature law"),
        Parameter("XTI", 3.0, "", "temperature exponent of IS"),
        Parameter("FC", 0.5, "", "forward-bias depletion capacitance coefficient"),
        Parameter("KF", 0.0, "", "flicker noise coefficient", support=S.IGNORED, note="noise only"),
        Parameter("AF", 0.0, "", "flicker noise exponent", support=S.IGNORED, note="noise only"),
        Parameter("ISS", 0.0, "A", "substrate junction saturation current"),
        Parameter("NS", 1.0, "", "substrate junction emission coefficient"),
        Parameter(
            "RCO", 0.01, "Ω", "epitaxial region resistance", support=S.UNSUPPORTED, inert=None, note="quasi-saturation"
        ),
        Parameter("VO", 10.0, "V", "carrier mobility knee voltage", support=S.IGNORED, note=_QUASI),
        Parameter("GAMMA", 1e-11, "", "epitaxial region doping factor", support=S.IGNORED, note=_QUASI),
        Parameter("QCO", 0.0, "C", "epitaxial region charge factor", support=S.IGNORED, note=_QUASI),
        Parameter("TLEV", 0.0, "", "temperature equation selector", support=S.UNSUPPORTED, note="only TLEV=0"),
        Parameter(
            "TLEVC", 0.0, "", "capacitance temperature equation selector", support=S.UNSUPPORTED, note="only TLEVC=0"
        ),
        *_coefficients(("BF", "BF"), ("BR", "BR"), ("IKF", "IKF"), ("IKR", "IKR"), ("IRB", "IRB"), ("NC", "NC")),
        *_coefficients(("NE", "NE"), ("NF", "NF"), ("NR", "NR"), ("RB", "RB"), ("RC", "RC"), ("RE", "RE")),
        *_coefficients(("RM", "RBM"), ("VAF", "VAF"), ("VAR", "VAR")),
        Parameter("CTC", 0.0, "1/K", "CJC temperature coefficient", support=S.IGNORED, note=_TLEVC),
        Parameter("CTE", 0.0, "1/K", "CJE temperature coefficient", support=S.IGNORED, note=_TLEVC),
        Parameter("CTS", 0.0, "1/K", "CJS temperature coefficient", support=S.IGNORED, note=_TLEVC),
        Parameter("TVJC", 0.0, "V/K", "VJC temperature coefficient", support=S.IGNORED, note=_TLEVC),
        Parameter("TVJE", 0.0, "V/K", "VJE temperature coefficient", support=S.IGNORED, note=_TLEVC),
        Parameter("TVJS", 0.0, "V/K", "VJS temperature coefficient", support=S.IGNORED, note=_TLEVC),
        *_coefficients(("ITF", "ITF"), ("TF", "TF"), ("TR", "TR"), ("MJE", "MJE"), ("MJC", "MJC")),
        *_coefficients(("MJS", "MJS"), ("NS", "NS")),
        Parameter("NKF", 0.5, "", "exponent of the high-current beta roll-off"),
        *(
            Parameter(
                f"TIS{suffix}{order}", 0.0, "1/K", f"IS{suffix} temperature coefficient", support=S.IGNORED, note=_TLEV3
            )
            for suffix in ("", "E", "C", "S")
            for order in (1, 2)
        ),
        Parameter("QUASIMOD", 0.0, "", "quasi-saturation temperature model selector", support=S.IGNORED, note=_QUASI),
        Parameter("VG", 1.206, "V", "quasi-saturation energy gap", support=S.IGNORED, note=_QUASI),
        Parameter("CN", 2.42, "", "RCO temperature exponent (2.2 for PNP)", support=S.IGNORED, note=_QUASI),
        Parameter("D", 0.87, "", "VO temperature exponent (0.52 for PNP)", support=S.IGNORED, note=_QUASI),
        *(
            Parameter(name, 1e99, unit, meaning, support=S.IGNORED, note=_SOA)
            for name, unit, meaning in (
                ("VBE_MAX", "V", "maximum B-E voltage"),
                ("VBC_MAX", "V", "maximum B-C voltage"),
                ("VCE_MAX", "V", "maximum C-E voltage"),
                ("PD_MAX", "W", "maximum power dissipation"),
                ("IC_MAX", "A", "maximum collector current"),
                ("IB_MAX", "A", "maximum base current"),
                ("TE_MAX", "°C", "maximum temperature"),
            )
        ),
        Parameter("RTH0", 0.0, "K/W", "thermal resistance", support=S.IGNORED, note=_SOA),
    ),
)

GRADING_MAX = 0.999  #: ngspice's limit of MJE, MJC, MJS (temperature coefficients included)
_FC_MAX = 0.9999


def derive(values: dict[str, float], given: frozenset[str], polarity: int, *, tnom: float, temp: float) -> list[Issue]:
    """ngspice's derived defaults and limits, in place.

    SUBS defaults to vertical for NPN and lateral for PNP, CN and D to their
    PNP values for a PNP; RBM to RB; an ISE or
    ISC above 1e-4 is a multiple of IS (SPICE2's rule); FC is limited to
    0.9999, NKF to 1 and the grading coefficients to 0.999, with a warning.
    """
    issues = []
    if "SUBS" not in given or values["SUBS"] not in (VERTICAL, LATERAL):
        values["SUBS"] = VERTICAL if polarity > 0 else LATERAL
    for name, pnp in (("CN", 2.2), ("D", 0.52)):
        if name not in given and polarity < 0:
            values[name] = pnp
    if "RBM" not in given:
        values["RBM"] = values["RB"]
    for leak in ("ISE", "ISC"):
        if leak in given and values[leak] > 1e-4:
            values[leak] *= values["IS"]
    if values["FC"] > _FC_MAX:
        issues.append(Issue("FC", "warning", f"BJT FC={values['FC']:g} is limited to 0.9999 (as ngspice does)"))
        values["FC"] = _FC_MAX
    if "NKF" in given and values["NKF"] > 1.0:
        issues.append(Issue("NKF", "warning", f"BJT NKF={values['NKF']:g} is limited to 1 (as ngspice does)"))
        values["NKF"] = 1.0
    dt = temp - tnom
    for grading in ("MJE", "MJC", "MJS"):
        scaled = values[grading] * (1 + values[f"T{grading}1"] * dt + values[f"T{grading}2"] * dt * dt)
        if scaled > GRADING_MAX:
            issues.append(Issue(grading, "warning", f"BJT {grading}={scaled:g} is limited to 0.999 (as ngspice does)"))
    return issues
