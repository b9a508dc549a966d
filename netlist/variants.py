"""A netlist read once and built again with other parameter values: what sweeps of numbers need.

Reading (cards, includes, the grammar) is done once; each `Deck.circuit`
call runs only the stages that evaluate numbers (hierarchy, parameters,
flattening, directives, checks), so a circuit built with ``params`` is
exactly the circuit of the netlist edited to give those ``.param`` values.
"""

from __future__ import annotations

import os
from collections.abc import Mapping

from .circuit import Circuit
from .diagnostics import Diagnostic, NetlistError
from .files import FileProblem, read_text
from .frontend import build_circuit, read_records
from .limits import Limits

__all__ = ["Deck"]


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

    def circuit(self, params: Mapping[str, float] | None = None, *, temperature: float | None = None) -> Circuit:
        """The circuit with top-level parameters ``params`` (name -> value) and the temperature [degrees C].

        Each parameter replaces the netlist's ``.param`` of that name (or is
        defined, when the netlist has none); ``temperature`` replaces
        ``.temp``. None keeps what the netlist says.

        Raises
        ------
        NetlistError
            When the values make the netlist wrong (a value a card refuses).
        """
        return build_circuit(self.title, self.records, self.filename, list(self.diagnostics), limits=self.limits,
                             files=self.files, params=params, temperature=temperature)  # fmt: skip
