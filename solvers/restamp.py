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
        self._dense = None  # the base's dense (E, A, B), made on first use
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

    def dense(self, circuit: Circuit) -> tuple[np.ndarray, np.ndarray, np.ndarray, tuple] | None:
        """Dense (E, A, B) and the sources of ``circuit`` from the base's, changed in place of a copy.

        The changed elements' stamps are added straight into dense copies
        (small circuits, many points: no sparse arithmetic per point). None
        when ``circuit`` has another structure or a change only a fresh
        assembly carries (then use `descriptor`).
        """
        pairs = self.changes(circuit)
        if pairs is None or not all(self._restampable(old, new) for old, new in pairs):
            return None
        if self._dense is None:
            self._dense = (self.desc.E.toarray(), self.desc.A.toarray(), self.desc.B.toarray())
        E, A, B = (m.copy() for m in self._dense)
        sources = list(self.desc.sources)
        for old, new in pairs:
            if isinstance(new, (el.VoltageSource, el.CurrentSource)):
                sources[self.index.input(new.name)] = new
            if isinstance(new, el.CurrentSource) or (isinstance(new, el.VoltageSource) and _same_row(old, new)):
                continue
            stamp = STAMPS[new.kind]([old, new], self.index)
            for target, triplets, scale in ((E, stamp.C, 1.0), (A, stamp.G, -1.0), (B, stamp.b, 1.0)):
                for rows, cols, values in triplets:
                    if rows.size != 2:  # not one entry per element: stamp each alone
                        return self._dense_alone(pairs)
                    for k, sign in ((0, -scale), (1, scale)):
                        if rows[k] >= 0 and cols[k] >= 0:
                            target[rows[k], cols[k]] += sign * values[k]
        return E, A, B, tuple(sources)

    def _dense_alone(self, pairs) -> tuple[np.ndarray, np.ndarray, np.ndarray, tuple]:
        """`dense` for changes whose stamps do not give one entry per element: each element stamped alone."""
        E, A, B = (m.copy() for m in self._dense)
        sources = list(self.desc.sources)
        for old, new in pairs:
            if isinstance(new, (el.VoltageSource, el.CurrentSource)):
                sources[self.index.input(new.name)] = new
            for element, sign in ((old, -1.0), (new, 1.0)):
                stamp = STAMPS[new.kind]([element], self.index)
                for target, triplets, scale in ((E, stamp.C, sign), (A, stamp.G, -sign), (B, stamp.b, sign)):
                    for rows, cols, values in triplets:
                        keep = (rows >= 0) & (cols >= 0)
                        np.add.at(target, (rows[keep], cols[keep]), scale * values[keep])
        return E, A, B, tuple(sources)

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
