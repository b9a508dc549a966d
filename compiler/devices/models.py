"""``.model`` cards -> validated parameter sets: the model types netc knows and :func:`resolve_model`.

A card's type keyword selects the device kind and its polarity (``NPN``/
``PNP``, ``NMOS``/``PMOS``, ``NJF``/``PJF``; a diode's is ``D``); its
``LEVEL`` selects the model, and netc computes level 1 of each kind (for a
diode, a BJT and a JFET that is ngspice's default; for a MOSFET,
Shichman-Hodges). Any other level is an error naming the model, since
reading its card as level 1 would give different answers.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

from . import bjt_parameters, diode, jfet, mos1_parameters
from .parameters import Issue, ModelParameters, ParameterTable
from .temperature import KELVIN

__all__ = ["ModelType", "MODEL_TYPES", "resolve_model"]

Derive = Callable[..., list[Issue]]


@dataclass(frozen=True)
class ModelType:
    """What a ``.model`` type keyword means.

    Attributes
    ----------
    kind : str
        Element letter of the instances (``D``, ``Q``, ``M``, ``J``).
    polarity : int
        +1 (diode, n-type) or -1 (p-type).
    table : ParameterTable
        The level-1 parameters.
    derive : callable
        ``derive(values, given, polarity, *, tnom, temp) -> issues``: ngspice's
        derived defaults and checks, applied to ``values`` in place.
    levels : mapping of int to str
        Levels ngspice has for this kind that netc does not compute, with their names.
    """

    kind: str
    polarity: int
    table: ParameterTable
    derive: Derive
    levels: Mapping[int, str]


_DIODE_LEVELS = {3: "the geometry diode"}
_BJT_LEVELS = {4: "VBIC", 6: "Mextram", 7: "HICUM level 0", 8: "HICUM level 2", 9: "VBIC"}
_JFET_LEVELS = {2: "Parker-Skellern"}
_MOS_LEVELS = {
    2: "Grove-Frohman",
    3: "the empirical MOS3",
    4: "BSIM1",
    5: "BSIM2",
    6: "Sakurai-Newton",
    8: "BSIM3",
    9: "MOS9",
    10: "BSIMSOI",
    14: "BSIM4",
    44: "EKV",
    49: "BSIM3",
    54: "BSIM4",
    57: "BSIMSOI",
}

MODEL_TYPES: dict[str, ModelType] = {
    "D": ModelType("D", 1, diode.TABLE, diode.derive, _DIODE_LEVELS),
    "NPN": ModelType("Q", 1, bjt_parameters.TABLE, bjt_parameters.derive, _BJT_LEVELS),
    "PNP": ModelType("Q", -1, bjt_parameters.TABLE, bjt_parameters.derive, _BJT_LEVELS),
    "NMOS": ModelType("M", 1, mos1_parameters.TABLE, mos1_parameters.derive, _MOS_LEVELS),
    "PMOS": ModelType("M", -1, mos1_parameters.TABLE, mos1_parameters.derive, _MOS_LEVELS),
    "NJF": ModelType("J", 1, jfet.TABLE, jfet.derive, _JFET_LEVELS),
    "PJF": ModelType("J", -1, jfet.TABLE, jfet.derive, _JFET_LEVELS),
}


def resolve_model(
    model_type: str, values: Mapping[str, float], *, temp: float = 27.0, tnom: float = 27.0
) -> ModelParameters:
    """Validate a ``.model`` card and apply ngspice's derived defaults.

    Parameters
    ----------
    model_type : str
        The card's type keyword (case-insensitive), a key of :data:`MODEL_TYPES`.
    values : mapping
        Parameter name -> value as the card gives them (names case-insensitive,
        aliases allowed, ``LEVEL`` among them); values in SI units, TNOM in °C.
    temp : float
        The circuit temperature (``.temp``, ``.options temp``) [°C].
    tnom : float
        The circuit's default measurement temperature (``.options tnom``) [°C],
        used when the card has no TNOM.

    Returns
    -------
    ModelParameters
        Every parameter's value, with the issues to report. An unsupported
        level comes back with that error only (its parameters are not level 1's).

    Raises
    ------
    ValueError
        For a type keyword netc does not know (the front end reports those).

    Examples
    --------
    >>> card = resolve_model("d", {"Is": 2e-14, "CJ0": 1e-12, "KF": 1e-16})
    >>> card["IS"], card["CJO"], card.polarity
    (2e-14, 1e-12, 1)
    >>> [(issue.name, issue.severity) for issue in card.issues]
    [('KF', 'warning')]
    >>> resolve_model("D", {"level": 3}).errors[0].message
    'diode LEVEL=3 (the geometry diode) is not supported: netc computes level 1'
    """
    kind = MODEL_TYPES.get(model_type.upper())
    if kind is None:
        raise ValueError(f"unknown model type {model_type!r}; netc knows {', '.join(MODEL_TYPES)}")
    card = {name: value for name, value in values.items() if name.upper() != "LEVEL"}
    level_names = [name for name in values if name.upper() == "LEVEL"]
    level = int(values[level_names[-1]]) if level_names else 1
    tnoms = [value for name, value in card.items() if name in kind.table and kind.table[name].name == "TNOM"]
    tnom_k = KELVIN + float(tnoms[-1] if tnoms else tnom)
    temp_k = KELVIN + float(temp)
    if level != 1:
        what = kind.levels.get(level, "a model netc does not know")
        issue = Issue(
            level_names[-1],
            "error",
            f"{kind.table.device} LEVEL={level} ({what}) is not supported: netc computes level 1",
            "use a level-1 model card",
        )
        return ModelParameters(
            kind.kind, model_type.upper(), kind.polarity, level, {}, frozenset(), tnom_k, temp_k, (issue,)
        )
    resolved, given, issues = kind.table.check(card, at_nominal=tnom_k == temp_k)
    resolved["TNOM"] = tnom_k - KELVIN
    issues += kind.derive(resolved, given, kind.polarity, tnom=tnom_k, temp=temp_k)
    return ModelParameters(
        kind.kind, model_type.upper(), kind.polarity, level, resolved, given, tnom_k, temp_k, tuple(issues)
    )
