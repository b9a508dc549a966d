"""``.model`` cards as a circuit holds them: each parameter evaluated in the scope of the level that defines it.

A model defined at the top level is one `Model` named as written; one
defined inside a subcircuit is one model per instance of that subcircuit,
named with the instance's prefix (``X1.qmod``), since its values may use
the instance's parameters. A parameter whose value is not a number as
written (``mfg=NXP``, ``version=3.3.0``) keeps the word, and the compiler,
which knows each device's parameter table
(``netc.compiler.devices.resolve_model``), decides what it means: nothing
for a parameter ngspice ignores, an error for one it would use.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .diagnostics import NetlistError, Span
from .expressions import Expression
from .params import Scope
from .records import ModelCard

__all__ = ["Model", "ModelParameter", "evaluate_model"]


@dataclass(frozen=True)
class ModelParameter:
    """One ``NAME=value`` of a ``.model`` card: the value as a float, or the word written when it is not a number."""

    name: str
    value: float | str
    span: Span | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Model:
    """A ``.model`` card with its values evaluated.

    Attributes
    ----------
    name : str
        The circuit's name for it: as written at the top level, ``X1.qmod`` in instance X1.
    type : str
        The type keyword, upper case: ``D``, ``NPN``, ``PNP``, ``NMOS``, ``PMOS``, ``NJF``, ``PJF``.
    parameters : tuple of ModelParameter
        In card order (a parameter given twice appears twice; the last counts).
    span : Span
        The card.
    """

    name: str
    type: str
    parameters: tuple[ModelParameter, ...]
    span: Span | None = field(default=None, compare=False)

    def values(self) -> dict[str, float | str]:
        """Parameter name (as written) -> value, the last of repeated names counting."""
        return {p.name: p.value for p in self.parameters}


def evaluate_model(card: ModelCard, name: str, scope: Scope) -> Model:
    """The `Model` of ``card`` named ``name``, its values evaluated in ``scope``.

    A bare word is a parameter's value when ``scope`` defines it, else the word itself.

    Raises
    ------
    NetlistError
        For an expression in braces or quotes that cannot be evaluated.
    """
    parameters = []
    for key, value, span in card.params:
        what = f".model {card.name} {key}: "
        if isinstance(value, str):
            found = scope.lookup(value.lower())
            parameters.append(ModelParameter(key, value if found is None else found, span))
        elif isinstance(value, Expression) or type(value) is float:
            parameters.append(ModelParameter(key, scope.value(value, what), span))
        else:  # pragma: no cover - the transformer builds only these
            raise NetlistError.at(span, f"{what}cannot read the value")
    return Model(name, card.type, tuple(parameters), card.span)
