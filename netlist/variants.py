"""A netlist read once and built again with other parameter values: what sweeps of numbers need.

Reading (cards, includes, the grammar) is done once; each `Deck.circuit`
call runs only the stages that evaluate numbers (hierarchy, parameters,
flattening, directives, checks), so a circuit built with ``params`` is
exactly the circuit of the netlist edited to give those ``.param`` values.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Mapping

from .circuit import Circuit
from .diagnostics import Diagnostic, NetlistError
from .files import FileProblem, read_text
from .frontend import build_circuit, read_records
from .limits import Limits
from .records import ParamCard
from .steps import StepCard

__all__ = ["Deck", "with_element_values"]


class Deck:
    """A netlist's records, read once, and its circuit (``circuit()``) for any top-level parameter values.

    Build one with `Deck.parse` (text) or `Deck.load` (a file).

    Examples
    --------
    >>> deck = Deck.parse("divider\\n.param r2=1k\\nV1 1 0 1\\nR1 1 2 1k\\nR2 2 0 {r2}\\n")
    >>> deck.circuit(params={"r2": 3e3}).element("R2").resistance
    3000.0
    """

    def __init__(self, title: str, records: list, filename: str, diagnostics: list[Diagnostic], *,
                 limits: Limits = Limits(), files: tuple = ()):  # fmt: skip
        self.title, self.records, self.filename = title, records, filename
        self.diagnostics, self.limits, self.files = tuple(diagnostics), limits, files
        defined = {d.name.lower() for r in records if isinstance(r, ParamCard) for d in r.params}
        self.defined = frozenset(defined)
        #: parameters only ``.step`` cards define, at their first values (LTspice needs no ``.param`` for them)
        self.defaults = {
            r.name.lower(): r.values[0]
            for r in records
            if isinstance(r, StepCard) and r.param and r.name.lower() not in defined
        }
        self.base = self.circuit()

    @classmethod
    def parse(cls, text: str, filename: str = "<string>", *, limits: Limits = Limits(),
              sandbox: str | os.PathLike | None = None) -> Deck:  # fmt: skip
        """Read netlist ``text`` (see ``netc.netlist.parse``); its circuit as written is ``deck.base``.

        Raises
        ------
        NetlistError
            With every positioned error found.
        """
        diagnostics: list[Diagnostic] = []
        read: list = []
        title, records = read_records(text, filename, diagnostics, limits=limits, sandbox=sandbox, read=read)
        return cls(title, records, filename, diagnostics, limits=limits, files=tuple(read))

    @classmethod
    def load(cls, path: str | os.PathLike, *, limits: Limits = Limits(),
             sandbox: str | os.PathLike | None = None) -> Deck:  # fmt: skip
        """Read the netlist file at ``path`` (see ``netc.netlist.load``)."""
        name = os.fspath(path)
        try:
            text = read_text(name, max_bytes=limits.max_file_bytes)
        except FileProblem as problem:
            raise NetlistError.at(None, str(problem)) from None
        return cls.parse(text, name, limits=limits, sandbox=sandbox)

    def circuit(self, params: Mapping[str, float] | None = None, *, temperature: float | None = None,
                rng=None) -> Circuit:  # fmt: skip
        """The circuit with top-level parameters ``params`` (name -> value) and the temperature [degrees C].

        Each parameter replaces the netlist's ``.param`` of that name (or is
        defined, when the netlist has none); ``temperature`` replaces
        ``.temp``. None keeps what the netlist says. With ``rng`` (a
        ``numpy.random.Generator``) the statistical functions (``agauss``...)
        draw from it: one Monte Carlo run (`monte_carlo`).

        Raises
        ------
        NetlistError
            When the values make the netlist wrong (a value a card refuses).
        """
        params = {**self.defaults, **{k.lower(): v for k, v in (params or {}).items()}}
        return build_circuit(self.title, self.records, self.filename, list(self.diagnostics), limits=self.limits,
                             files=self.files, params=params, temperature=temperature, rng=rng)  # fmt: skip

    def monte_carlo(self, run: int, seed: int, point: Mapping[str, float] | None = None) -> Circuit:
        """Monte Carlo run ``run`` (0, 1, ...) of seed ``seed``: the same pair gives the same circuit.

        Each run draws from its own stream, ``numpy.random.default_rng([seed, run])``,
        so a run does not depend on how many came before it. ``point`` fixes values as `at` does.
        """
        import numpy as np

        return self.at(point or {}, rng=np.random.default_rng([seed, run]))

    def at(self, point: Mapping[str, float], *, rng=None) -> Circuit:
        """The circuit at one step: ``temp``, sources (DC value), resistors (resistance) and parameters by name.

        A parameter's name sets the parameter; else a name that is an
        independent source or a resistor sets that element (its DC value or
        resistance as computed, temperature coefficients included); ``temp``
        sets the temperature; ``rng`` as for `circuit`.
        """
        elements = {name: value for name, value in point.items() if self._is_element(name)}
        temperature = next((v for k, v in point.items() if k.lower() == "temp"), None)
        params = {k: v for k, v in point.items() if k not in elements and k.lower() != "temp"}
        fresh = params or temperature is not None or rng is not None
        circuit = self.circuit(params, temperature=temperature, rng=rng) if fresh else self.base
        return with_element_values(circuit, elements) if elements else circuit

    def _is_element(self, name: str) -> bool:
        """Whether a step of ``name`` sets an element: a parameter of that name (any case) wins, as LTspice's ``param``."""
        key = name.lower()
        return key not in self.defined and key not in self.defaults and _steppable(self.base, name)

    def step_problem(self, name: str) -> str | None:
        """Why ``name`` cannot be stepped (it names nothing, or an element other than a source or resistor), or None."""
        key = name.lower()
        if key == "temp" or key in self.defined or key in self.defaults or _steppable(self.base, name):
            return None
        if self.base.has_element(name):
            return (f"{self.base.element(name).name} is a {self.base.element(name).kind}: netc steps the values of "
                    "sources and resistors; write its value as a .param and step that")  # fmt: skip
        return f"{name!r} is no .param, source, resistor or TEMP of the netlist"

    def fixed(self, point: Mapping[str, float]) -> FixedDeck:
        """This deck with ``point``'s values (as `at` takes them) fixed: a sweep inside a step."""
        return FixedDeck(self, dict(point))


class FixedDeck:
    """A `Deck` with some values fixed (`Deck.fixed`): ``base`` and ``circuit`` as a deck's, those values in."""

    def __init__(self, deck: Deck, point: dict[str, float]):
        self.deck, self.point = deck, point
        self.base = deck.at(point)

    def circuit(self, params: Mapping[str, float] | None = None, *, temperature: float | None = None,
                rng=None) -> Circuit:  # fmt: skip
        extra = dict(params or {}) | ({} if temperature is None else {"temp": temperature})
        return self.deck.at({**self.point, **extra})


def _steppable(circuit: Circuit, name: str) -> bool:
    return circuit.has_element(name) and circuit.element(name).kind in ("vsource", "isource", "resistor")


def with_element_values(circuit: Circuit, values: Mapping[str, float]) -> Circuit:
    """``circuit`` with sources at other DC values and resistors at other resistances, by element name (any case)."""
    wanted = {name.lower(): value for name, value in values.items()}
    elements = list(circuit.elements)
    for position, element in enumerate(elements):
        value = wanted.get(element.name.lower())
        if value is None:
            continue
        if element.kind == "resistor":
            elements[position] = dataclasses.replace(element, resistance=float(value), ac_resistance=None)
        else:
            elements[position] = dataclasses.replace(element, dc=float(value))
    return dataclasses.replace(circuit, elements=tuple(elements))
