"""ngspice's resistor model, ``.model NAME R (...)``: the semiconductor resistor and model defaults.

``Rname n+ n- [R] [mname] [l=L] [w=W] ...`` takes its resistance, when the
card gives none, from the model's geometry, as ngspice 39 computes it
(``ressetup.c``/``restemp.c``; each rule checked with ``ngspice -b``)::

    R = RSH (L - 2 SHORT) / (W - 2 NARROW)   when L W RSH > 0
    R = the model's R=                       otherwise

with L and W the instance's ``l=``/``w=``, by default the model's ``L`` and
``DEFW`` (``W``), both 10 um. A resistance on the card wins over both. The
model's ``TC1``, ``TC2`` and ``TCE`` apply when the card gives none of its
own, and ``TCE`` given anywhere wins over every ``TC1``/``TC2``; the model's
``TNOM`` replaces the circuit's nominal temperature
(`netc.netlist.resistors` applies them). The flicker-noise parameters
(``KF``, ``AF``, ``LF``, ``WF``, ``EF``) feed a noise netc does not compute,
and ``BV_MAX`` a safe-operating-area check netc does not make: a non-zero
``KF`` is warned about, the rest read silently. A parameter ngspice does not
know is warned about and ignored, as ngspice ignores it.
"""

from __future__ import annotations

from .diagnostics import Diagnostic, NetlistError, Span, warning

__all__ = ["MODEL_PARAMETERS", "model_defaults", "geometric_resistance"]

#: every name ngspice 39's resistor model takes, lower case -> its canonical name
MODEL_PARAMETERS = {
    "rsh": "rsh", "narrow": "narrow", "dw": "narrow", "short": "short", "dlr": "short",
    "tc1": "tc1", "tc1r": "tc1", "tc2": "tc2", "tc2r": "tc2", "tce": "tce",
    "defw": "defw", "w": "defw", "l": "defl", "tnom": "tnom", "r": "r", "res": "r",
    "kf": "kf", "af": "af", "lf": "lf", "wf": "wf", "ef": "ef", "bv_max": "bv_max",
}  # fmt: skip

#: ngspice's defaults for the geometry [m]
DEFAULT_WIDTH = DEFAULT_LENGTH = 10e-6


def model_defaults(model) -> tuple[dict[str, float], list[Diagnostic]]:
    """The parameters of ``model`` (a `netc.netlist.models.Model` of type R) by canonical name, and
    warnings about the ones netc ignores.

    The model's class is not imported here: `netc.netlist.models` imports
    the kinds, which import this module.

    Raises
    ------
    NetlistError
        At the parameter when its value is not a number.
    """
    found, notes, spelled = {}, [], {}
    for parameter in model.parameters:
        where = parameter.span or model.span
        canonical = MODEL_PARAMETERS.get(parameter.name.lower())
        if canonical is None:
            notes.append(warning(where, f".model {model.name}: unknown resistor parameter "
                                 f"{parameter.name.upper()} is ignored (as ngspice does)"))  # fmt: skip
            continue
        if isinstance(parameter.value, str):
            raise NetlistError.at(where, f".model {model.name}: {parameter.name.upper()}={parameter.value} is not a "
                                  "number", "give a number, or a parameter defined by .param")  # fmt: skip
        if canonical in spelled:
            notes.append(warning(where, f".model {model.name}: resistor parameter {canonical.upper()} is given twice "
                                 f"(as {spelled[canonical]} and {parameter.name.upper()}); the last one counts"))  # fmt: skip
        found[canonical], spelled[canonical] = float(parameter.value), parameter.name.upper()
    if found.get("kf", 0.0) != 0.0:
        notes.append(warning(model.span, f".model {model.name}: KF (the resistor's flicker noise) is not computed; "
                             "the noise analysis has the thermal noise only"))  # fmt: skip
    return found, notes


def geometric_resistance(
    model: dict[str, float], length: float | None, width: float | None, what: str, span: Span | None
) -> tuple[float, list[Diagnostic]]:
    """The resistance of an instance whose card gives none, from its model (see the module), and warnings.

    Raises
    ------
    NetlistError
        At ``span`` when neither the geometry (L W RSH > 0) nor the model's R= gives one.
    """
    rsh = model.get("rsh", 0.0)
    length = model.get("defl", DEFAULT_LENGTH) if length is None else length
    width = model.get("defw", DEFAULT_WIDTH) if width is None else width
    if length * width * rsh > 0.0:
        effective = width - 2.0 * model.get("narrow", 0.0)
        if effective == 0.0:
            note = warning(span, f"{what}the effective width W - 2 NARROW is 0: the resistance is infinite (an open "
                           "circuit), as in ngspice", "check W and the model's NARROW")  # fmt: skip
            return float("inf"), [note]
        return rsh * (length - 2.0 * model.get("short", 0.0)) / effective, []
    if "r" in model:
        return model["r"], []
    raise NetlistError.at(span, f"{what}no resistance: the card gives none, and its model neither R= nor a "
                          "geometry (L W RSH > 0)", "give the resistance on the card, or RSH (with L and W) or R= "
                          "in the model")  # fmt: skip
