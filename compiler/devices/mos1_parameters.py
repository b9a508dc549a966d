"""The level-1 MOSFET's model parameters (ngspice 39, Shichman-Hodges) and its derived defaults.

With TOX given, ngspice derives KP from U0 (600 cm²/Vs by default) and the
oxide capacitance when KP is not given, and, with NSUB given, PHI, GAMMA and
VTO from the substrate doping, the gate type TPG and the surface state
density NSS (``mos1temp.c``), at the model's TNOM.
"""

from __future__ import annotations

import math

from .parameters import Issue, Parameter, ParameterTable
from .parameters import Support as S
from .temperature import CHARGE, EPS0, silicon_gap, thermal_voltage

__all__ = ["INSTANCE_DEFAULTS", "TABLE", "derive", "oxide_capacitance"]

#: instance parameters ngspice 39 takes from the card where an instance gives none (`netc.netlist.devices`
#: applies them; its ``showmod`` does not print them): name -> (default, unit, meaning)
INSTANCE_DEFAULTS = {
    "W": (1e-4, "m", "channel width"),
    "L": (1e-4, "m", "channel length"),
    "AD": (0.0, "m²", "drain area"),
    "AS": (0.0, "m²", "source area"),
    "PD": (0.0, "m", "drain perimeter"),
    "PS": (0.0, "m", "source perimeter"),
    "NRD": (1.0, "", "drain squares"),
    "NRS": (1.0, "", "source squares"),
}

TABLE = ParameterTable(
    "M",
    "MOSFET",
    (
        Parameter("VTO", 0.0, "V", "zero-bias threshold voltage (derived from NSUB when not given)", ("VT0",)),
        Parameter("KP", 2e-5, "A/V²", "transconductance parameter (derived from U0 and TOX when not given)"),
        Parameter("GAMMA", 0.0, "√V", "body-effect coefficient (derived from NSUB when not given)"),
        Parameter("PHI", 0.6, "V", "surface potential (derived from NSUB when not given)"),
        Parameter("LAMBDA", 0.0, "1/V", "channel-length modulation"),
        Parameter("RD", 0.0, "Ω", "drain ohmic resistance"),
        Parameter("RS", 0.0, "Ω", "source ohmic resistance"),
        Parameter("CBD", 0.0, "F", "zero-bias bulk-drain junction capacitance"),
        Parameter("CBS", 0.0, "F", "zero-bias bulk-source junction capacitance"),
        Parameter("IS", 1e-14, "A", "bulk junction saturation current"),
        Parameter("PB", 0.8, "V", "bulk junction potential"),
        Parameter("CGSO", 0.0, "F/m", "gate-source overlap capacitance per channel width"),
        Parameter("CGDO", 0.0, "F/m", "gate-drain overlap capacitance per channel width"),
        Parameter("CGBO", 0.0, "F/m", "gate-bulk overlap capacitance per channel length"),
        Parameter("RSH", 0.0, "Ω/sq", "drain and source diffusion sheet resistance"),
        Parameter("CJ", 0.0, "F/m²", "zero-bias bulk junction bottom capacitance per area"),
        Parameter("MJ", 0.5, "", "bulk junction bottom grading coefficient"),
        Parameter("CJSW", 0.0, "F/m", "zero-bias bulk junction sidewall capacitance per perimeter"),
        Parameter("MJSW", 0.5, "", "bulk junction sidewall grading coefficient"),
        Parameter("JS", 0.0, "A/m²", "bulk junction saturation current per area"),
        Parameter("TOX", 0.0, "m", "oxide thickness (no gate capacitance when 0)"),
        Parameter("LD", 0.0, "m", "lateral diffusion"),
        Parameter("U0", 0.0, "cm²/Vs", "surface mobility (600 with TOX when not given)", ("UO",)),
        Parameter("FC", 0.5, "", "forward-bias depletion capacitance coefficient"),
        Parameter("NSUB", 0.0, "1/cm³", "substrate doping"),
        Parameter("TPG", 0.0, "", "gate material: +1 opposite to substrate, -1 same, 0 aluminium (1 with NSUB)"),
        Parameter("NSS", 0.0, "1/cm²", "surface state density"),
        Parameter("TNOM", 27.0, "°C", "parameter measurement temperature"),
        Parameter("KF", 0.0, "", "flicker noise coefficient", support=S.IGNORED, note="noise only"),
        Parameter("AF", 1.0, "", "flicker noise exponent", support=S.IGNORED, note="noise only"),
        *(
            Parameter(name, default, unit, f"the instances' {meaning} where they give none")
            for name, (default, unit, meaning) in INSTANCE_DEFAULTS.items()
        ),
    ),
)

_NI = 1.45e16  # intrinsic carrier density of silicon [1/m³], as ngspice has it


def oxide_capacitance(tox):
    """Gate oxide capacitance per area [F/m²] of an oxide ``tox`` [m] thick (ngspice's 3.9 eps0 / TOX)."""
    return 3.9 * EPS0 / tox


def derive(values: dict[str, float], given: frozenset[str], polarity: int, *, tnom: float, temp: float) -> list[Issue]:
    """ngspice's derived defaults, in place: KP from U0 and TOX, PHI, GAMMA and VTO from NSUB."""
    if values["PHI"] <= 0:
        return [Issue("PHI", "error", f"MOSFET PHI={values['PHI']:g} must be positive (ngspice refuses it too)")]
    if "TOX" not in given or values["TOX"] == 0:
        return []
    cox = oxide_capacitance(values["TOX"])
    if "KP" not in given:
        if "U0" not in given:
            values["U0"] = 600.0
        values["KP"] = values["U0"] * cox * 1e-4
    if "NSUB" not in given:
        return []
    doping = values["NSUB"] * 1e6
    if not doping > _NI:
        return [Issue("NSUB", "error", f"MOSFET NSUB={values['NSUB']:g} is below the intrinsic density 1.45e10 cm⁻³")]
    gap = silicon_gap(tnom)
    if "PHI" not in given:
        values["PHI"] = max(0.1, 2 * thermal_voltage(tnom) * math.log(doping / _NI))
    fermis = polarity * 0.5 * values["PHI"]
    if "TPG" not in given:
        values["TPG"] = 1.0
    work = 3.2
    if values["TPG"] != 0:
        work = 3.25 + 0.5 * gap - polarity * values["TPG"] * 0.5 * gap
    difference = work - (3.25 + 0.5 * gap + fermis)
    if "GAMMA" not in given:
        values["GAMMA"] = math.sqrt(2 * 11.70 * EPS0 * CHARGE * doping) / cox
    if "VTO" not in given:
        flatband = difference - values["NSS"] * 1e4 * CHARGE / cox
        values["VTO"] = flatband + polarity * (values["GAMMA"] * math.sqrt(values["PHI"]) + values["PHI"])
    return []
