"""Model-parameter tables: one row per ngspice parameter, and the check that turns a card's values into a parameter set.

A table lists every model parameter ngspice 39 knows for one device kind
(its ``.model`` parameter names, as ``showmod`` prints them), with aliases,
ngspice's default, the unit, a one-line meaning and how netc treats it
(:class:`Support`). :meth:`ParameterTable.check` reads ``{name: value}`` as a
``.model`` card gives them (names case-insensitive) and returns the values by
canonical name, which names were given, and one :class:`Issue` per name the
front end should report: a warning for a name ngspice does not know (it
ignores it too) or a parameter netc ignores without changing any answer, an
error for a parameter whose effect netc does not reproduce.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

__all__ = ["Support", "Parameter", "Issue", "ParameterTable", "ModelParameters", "Stack", "stack"]


class Support(enum.Enum):
    """How netc treats a parameter."""

    #: netc computes with it as ngspice does
    SUPPORTED = "supported"
    #: no effect on any DC, AC or transient answer (noise, safe-operating-area limits, or
    #: a parameter that only acts together with an unsupported one); a warning when given
    IGNORED = "ignored"
    #: changes the answer and netc does not reproduce it: an error when given a value
    #: other than its ``inert`` one
    UNSUPPORTED = "unsupported"
    #: a temperature coefficient: no effect at the model's TNOM, an error at any other
    #: device temperature when given a value other than its ``inert`` one
    TEMPERATURE = "temperature"


@dataclass(frozen=True)
class Parameter:
    """One model parameter of a device kind.

    Attributes
    ----------
    name : str
        Canonical name, upper case (``CJO``).
    default : float
        ngspice 39's value when the card does not give it (``showmod``'s). Where
        ngspice derives the value from others when it is not given, ``meaning``
        says how, and the device's model resolution does it.
    unit : str
        SI unit, ``""`` when dimensionless.
    meaning : str
        One line.
    aliases : tuple of str
        Other names ngspice accepts for it (``CJ0``, ``CJ``).
    support : Support
        How netc treats it.
    inert : float or None
        For an unsupported or temperature parameter, the value at which it has no
        effect (given that value, it is accepted silently); ``None`` means any given
        value has an effect. Defaults to ``default``.
    note : str
        Why it is ignored or unsupported, for the issue's message.
    """

    name: str
    default: float
    unit: str
    meaning: str
    aliases: tuple[str, ...] = ()
    support: Support = Support.SUPPORTED
    inert: float | None = field(default=math.nan)
    note: str = ""

    def __post_init__(self) -> None:
        if self.inert is not None and math.isnan(self.inert):
            object.__setattr__(self, "inert", self.default)

    def is_inert(self, value: float) -> bool:
        """Whether ``value`` leaves the answers as if the parameter were not given."""
        return self.inert is not None and value == self.inert


@dataclass(frozen=True)
class Issue:
    """Something the front end reports about one model parameter, by name.

    Attributes
    ----------
    name : str
        The parameter as the card wrote it (or the canonical name of a derived problem).
    severity : {"warning", "error"}
        An error means netc would answer differently from ngspice.
    message : str
        What is wrong, in one sentence.
    hint : str
        What to do about it, or ``""``.
    """

    name: str
    severity: str
    message: str
    hint: str = ""


@dataclass(frozen=True)
class ParameterTable:
    """The model parameters of one device kind.

    Parameters
    ----------
    kind : str
        The element letter (``D``, ``Q``, ``M``, ``J``).
    device : str
        The device's name in messages (``diode``, ``BJT``, ...).
    parameters : iterable of Parameter
        In ngspice's order.
    """

    kind: str
    device: str
    parameters: tuple[Parameter, ...]
    _index: Mapping[str, Parameter] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "parameters", tuple(self.parameters))
        index: dict[str, Parameter] = {}
        for parameter in self.parameters:
            for name in (parameter.name, *parameter.aliases):
                if name.upper() in index:
                    raise ValueError(f"{self.device} parameter name {name} is listed twice")
                index[name.upper()] = parameter
        object.__setattr__(self, "_index", index)

    def __iter__(self):
        return iter(self.parameters)

    def __contains__(self, name: str) -> bool:
        return name.upper() in self._index

    def __getitem__(self, name: str) -> Parameter:
        """The parameter a name or alias stands for (case-insensitive); KeyError if none."""
        return self._index[name.upper()]

    def defaults(self) -> dict[str, float]:
        """Every parameter's default, by canonical name."""
        return {p.name: p.default for p in self.parameters}

    def check(
        self, values: Mapping[str, float], *, at_nominal: bool = True
    ) -> tuple[dict[str, float], frozenset[str], list[Issue]]:
        """Read a card's values against the table.

        Parameters
        ----------
        values : mapping
            Parameter name (any case, aliases allowed) -> value.
        at_nominal : bool
            Whether the device runs at its model's TNOM, where temperature
            coefficients have no effect.

        Returns
        -------
        values : dict
            Every parameter by canonical name: the card's value, else the default.
        given : frozenset of str
            Canonical names the card gave.
        issues : list of Issue
            Unknown names (warning), a parameter given twice under two names
            (warning: the later one counts, as in ngspice), ignored parameters
            (warning), unsupported ones with an effective value (error).
        """
        resolved, given, issues = self.defaults(), set(), []
        spelled: dict[str, str] = {}
        for name, value in values.items():
            parameter = self._index.get(name.upper())
            if parameter is None:
                issues.append(
                    Issue(
                        name, "warning", f"unknown {self.device} parameter {name.upper()} is ignored (as ngspice does)"
                    )
                )
                continue
            if parameter.name in given:
                issues.append(
                    Issue(
                        name,
                        "warning",
                        f"{self.device} parameter {parameter.name} is given twice "
                        f"(as {spelled[parameter.name]} and {name.upper()}); the last one counts",
                    )
                )
            resolved[parameter.name], spelled[parameter.name] = float(value), name.upper()
            given.add(parameter.name)
        for canonical in sorted(given, key=[p.name for p in self.parameters].index):
            issue = self._support_issue(self[canonical], spelled[canonical], resolved[canonical], at_nominal)
            if issue is not None:
                issues.append(issue)
        return resolved, frozenset(given), issues

    def _support_issue(self, parameter: Parameter, spelled: str, value: float, at_nominal: bool) -> Issue | None:
        label = f"{self.device} parameter {spelled}"
        if parameter.support is Support.IGNORED:
            why = f" ({parameter.note})" if parameter.note else ""
            return Issue(spelled, "warning", f"{label} is ignored{why}")
        if parameter.support is Support.UNSUPPORTED and not parameter.is_inert(value):
            why = f": {parameter.note}" if parameter.note else ""
            return Issue(spelled, "error", f"{label} is not supported{why}", _inert_hint(parameter))
        if parameter.support is Support.TEMPERATURE and not at_nominal and not parameter.is_inert(value):
            return Issue(
                spelled,
                "error",
                f"{label} (a temperature coefficient) is not supported away from the model's TNOM",
                "simulate at TNOM, or " + _inert_hint(parameter),
            )
        return None


def _inert_hint(parameter: Parameter) -> str:
    if parameter.inert is None:
        return f"remove {parameter.name} from the model"
    return f"remove {parameter.name} or set it to {parameter.inert:g}"


@dataclass(frozen=True)
class ModelParameters:
    """A validated ``.model`` card: every parameter's value, ngspice's derived defaults applied.

    Built by :func:`netc.compiler.devices.models.resolve_model`; the device
    modules build their instance arrays from it.

    Attributes
    ----------
    kind : str
        Element letter: ``D``, ``Q``, ``M`` or ``J``.
    model_type : str
        The card's type keyword: ``D``, ``NPN``, ``PNP``, ``NMOS``, ``PMOS``, ``NJF``, ``PJF``.
    polarity : int
        ngspice's ``type``: +1 for a diode and n-type devices, -1 for p-type.
    level : int
        The model level (netc computes level 1 of each kind).
    values : mapping
        Canonical parameter name -> value (card units: TNOM in degrees Celsius).
    given : frozenset of str
        Canonical names the card gave (ngspice's "given" flags, which some
        equations test).
    tnom, temp : float
        The model's measurement temperature and the device temperature [K].
    issues : tuple of Issue
        What the front end should report; an ``error`` means netc would not
        reproduce ngspice with this card.
    """

    kind: str
    model_type: str
    polarity: int
    level: int
    values: Mapping[str, float]
    given: frozenset[str]
    tnom: float
    temp: float
    issues: tuple[Issue, ...] = ()

    def __getitem__(self, name: str) -> float:
        """A parameter's value by canonical name."""
        return self.values[name]

    @property
    def errors(self) -> tuple[Issue, ...]:
        """The issues of severity ``error``."""
        return tuple(issue for issue in self.issues if issue.severity == "error")


@dataclass(frozen=True, eq=False)
class Stack:
    """The models of N instances side by side: each parameter as an array, one entry per instance.

    What a device's ``build`` starts from, so that its temperature update is
    one vectorised pass however many models the instances use.
    """

    values: Mapping[str, np.ndarray]
    given_names: tuple[frozenset[str], ...]
    polarity: np.ndarray
    temp: np.ndarray  #: [K]
    tnom: np.ndarray  #: [K]

    def __getitem__(self, name: str) -> np.ndarray:
        return self.values[name]

    def given(self, *names: str) -> np.ndarray:
        """Per instance, whether its card gave any of ``names``."""
        return np.array([not given.isdisjoint(names) for given in self.given_names], dtype=bool)

    def __len__(self) -> int:
        return len(self.polarity)


def stack(models: Sequence[ModelParameters], kind: str, table: ParameterTable) -> Stack:
    """Stack the models of N instances of one kind (ValueError for a model of another kind)."""
    if any(model.kind != kind for model in models):
        raise ValueError(f"a {table.device} takes models of kind {kind}")
    position: dict[int, int] = {}  # many instances share a few cards: each distinct card's values are read once
    distinct = []
    for model in models:
        if id(model) not in position:
            position[id(model)] = len(distinct)
            distinct.append(model)
    which = np.array([position[id(model)] for model in models], dtype=np.intp)
    array = lambda values: np.array(list(values), dtype=float)[which]
    return Stack(
        values={name: array(model.values[name] for model in distinct) for name in table.defaults()},
        given_names=tuple(model.given for model in models),
        polarity=array(model.polarity for model in distinct),
        temp=array(model.temp for model in distinct),
        tnom=array(model.tnom for model in distinct),
    )
