"""Named signals: the states, inputs and outputs of a system, and where each one sits.

The python-control idiom: a system keeps ``input_index``, ``output_index``
and ``state_index`` (name -> position) and answers ``find_input(name)``
(the position, or None); ``pick`` does the same but explains a missing or
ambiguous name, with a did-you-mean hint. Lookups ignore case, as SPICE
names do. Models, transfer-function collections and compilations share
this base, so no caller writes its own lookup.
"""

from __future__ import annotations

from netc.netlist.diagnostics import CircuitError, suggestion

__all__ = ["CIRCUIT_NOUNS", "NamedSignals"]


def _article(noun: str) -> str:
    return "an" if noun[:1] in "aeiou" else "a"


#: how errors about a circuit's signals call them (the systems compiled from a circuit)
CIRCUIT_NOUNS = {"input": "independent source", "output": "output signal", "state": "state"}


class NamedSignals:
    """Positions of named states, inputs and outputs; subclasses provide the ``states``, ``inputs`` and ``outputs`` tuples.

    Attributes
    ----------
    nouns : what error messages call each kind of signal (``"input"``: ``"independent source"``
        for a circuit's systems)
    owner : what error messages say holds the signals (``"the model"``, ``"the circuit"``)
    """

    states: tuple[str, ...] = ()
    inputs: tuple[str, ...] = ()
    outputs: tuple[str, ...] = ()
    nouns = {"input": "input", "output": "output", "state": "state"}
    owner = "the model"

    @property
    def input_index(self) -> dict[str, int]:
        """Input name -> position."""
        return {name: k for k, name in enumerate(self.inputs)}

    @property
    def output_index(self) -> dict[str, int]:
        """Output name -> position."""
        return {name: k for k, name in enumerate(self.outputs)}

    @property
    def state_index(self) -> dict[str, int]:
        """State name -> position."""
        return {name: k for k, name in enumerate(self.states)}

    def _names(self, kind: str) -> tuple[str, ...]:
        return {"input": self.inputs, "output": self.outputs, "state": self.states}[kind]

    def _find(self, kind: str, name: str) -> int | None:
        wanted = str(name).lower()
        return next((k for k, known in enumerate(self._names(kind)) if known.lower() == wanted), None)

    def find_input(self, name: str) -> int | None:
        """The position of the input ``name`` (any case), or None."""
        return self._find("input", name)

    def find_output(self, name: str) -> int | None:
        """The position of the output ``name`` (any case), or None."""
        return self._find("output", name)

    def find_state(self, name: str) -> int | None:
        """The position of the state ``name`` (any case), or None."""
        return self._find("state", name)

    def pick(self, kind: str, name: str | None = None, *, option: str = "") -> int:
        """The position of the ``kind`` (``"input"``, ``"output"``, ``"state"``) ``name``; the only one when ``name`` is None.

        Parameters
        ----------
        kind : which names to look in
        name : the name (any case), or None for the only signal of that kind
        option : how the caller chooses one (``"--input SRC (input=)"``), for the hint

        Raises
        ------
        CircuitError
            When ``name`` is unknown (with a did-you-mean hint), or None while
            there is not exactly one signal of that kind.
        """
        names, noun = self._names(kind), self.nouns[kind]
        if name is None:
            if len(names) == 1:
                return 0
            if not names:
                raise CircuitError.at(None, f"{self.owner} has no {noun}s, so there is none to choose")
            example = f", e.g. {option.split()[0]} {names[0]}" if names and option else ""
            raise CircuitError.at(
                None,
                f"{self.owner} has {len(names)} {noun}s ({', '.join(names)}): choose one",
                f"give {option}{example}" if option else None,
            )
        found = self._find(kind, name)
        if found is None:
            raise CircuitError.at(
                None, f"{name!r} is not {_article(noun)} {noun} of {self.owner}", suggestion(name, names)
            )
        return found
