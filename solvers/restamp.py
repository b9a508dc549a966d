"""One circuit's MNA equations, assembled once, for circuits that differ from it only in element values.

Sweeps (``.dc``, ``.step``, Monte Carlo) solve many circuits of one
structure: the same elements by name, kind and nodes, in the same order,
with other values. `Restamp` keeps the first one's descriptor and gives
each later circuit's as the kept matrices plus the new stamps of the
elements whose values changed, minus their old ones; a changed source
value only changes the input vector u, so the matrices (and a factorization
of them) stay the very same objects. A circuit of another structure, or a
change the stamps of single elements cannot carry (an inductor under a
coupling, a resistance of zero), is assembled afresh.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np

from netc.compiler.mna.assemble import assemble, assemble_mna
from netc.compiler.mna.stamps import STAMPS, Stamp
from netc.netlist import elements as el
from netc.netlist.circuit import Circuit

__all__ = ["Restamp"]


class Restamp:
    """The descriptor of ``circuit`` for ``outputs``, and of circuits of its structure (see the module docstring).

    Parameters
    ----------
    circuit : the first circuit of the sweep
    outputs : signals, as ``netc.compiler.build_descriptor`` takes them
    """

    def __init__(self, circuit: Circuit, outputs: Sequence[str] | None = None):
        self.circuit = circuit
        self.desc, self.index = assemble_mna(circuit, outputs)
        self.outputs = tuple(self.desc.outputs)
        self._coupled = any(isinstance(e, el.MutualInductance) for e in circuit.elements)

    def changes(self, circuit: Circuit) -> list[tuple[el.Element, el.Element]] | None:
        """The (old, new) elements whose values differ, or None when ``circuit`` has another structure."""
        base = self.circuit
        if circuit is base:
            return []
        if len(circuit.elements) != len(base.elements) or circuit.nodes != base.nodes:
            return None
        pairs = []
        for old, new in zip(base.elements, circuit.elements):
            if new is old:
                continue
            if type(new) is not type(old) or new.name != old.name or new.nodes != old.nodes:
                return None
            if new != old:
                pairs.append((old, new))
        return pairs

    def descriptor(self, circuit: Circuit):
        """The descriptor of ``circuit``: restamped when it has the base's structure, else assembled afresh."""
        pairs = self.changes(circuit)
        if pairs is None or not all(self._restampable(old, new) for old, new in pairs):
            return assemble_mna(circuit, self.outputs)[0]
        if not pairs:
            return self.desc
        sources = list(self.desc.sources)
        for _, new in pairs:
            if isinstance(new, (el.VoltageSource, el.CurrentSource)):
                sources[self.index.input(new.name)] = new
        if all(isinstance(new, el.CurrentSource) or _same_row(old, new) for old, new in pairs):
            return dataclasses.replace(self.desc, sources=tuple(sources))
        old_stamp, new_stamp = Stamp(), Stamp()
        for kind in {type(new) for _, new in pairs}:
            olds = [old for old, new in pairs if type(new) is kind]
            news = [new for _, new in pairs if type(new) is kind]
            old_stamp.extend(STAMPS[kind.kind](olds, self.index))
            new_stamp.extend(STAMPS[kind.kind](news, self.index))
        n, m = self.desc.E.shape[0], self.desc.B.shape[1]
        return dataclasses.replace(
            self.desc,
            E=self.desc.E + assemble(new_stamp.C, (n, n)) - assemble(old_stamp.C, (n, n)),
            A=self.desc.A - assemble(new_stamp.G, (n, n)) + assemble(old_stamp.G, (n, n)),
            B=self.desc.B + assemble(new_stamp.b, (n, m)) - assemble(old_stamp.b, (n, m)),
            sources=tuple(sources),
        )

    def _restampable(self, old: el.Element, new: el.Element) -> bool:
        """Whether the element's own stamps carry the change (its value is one a linear model holds)."""
        value = new.value
        if value is not None and not np.isfinite(value):
            return False
        if isinstance(new, el.Resistor) and new.resistance == 0:
            return False
        return not (self._coupled and isinstance(new, el.Inductor))


def _same_row(old: el.Element, new: el.Element) -> bool:
    """Whether a voltage source changed only in what it drives (u), not in its row (a port's z0)."""
    return isinstance(new, el.VoltageSource) and (old.port, old.z0) == (new.port, new.z0)
