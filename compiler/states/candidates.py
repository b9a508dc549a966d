"""Candidate states: every capacitor voltage and inductor current, as rows over the MNA unknowns.

``P`` maps the unknowns to the candidates (q = P x: v(n+) - v(n-) for a
capacitor, the branch current for an inductor) and ``M`` holds the
capacitances and the inductance matrix, so that the dynamic part of the MNA
equations is  E = P^T M P.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.sparse as sp

from netc.compiler.exporters.names import unflattened_name
from netc.compiler.mna.triplets import csr
from netc.compiler.mna.unknowns import Unknowns
from netc.netlist import elements as el
from netc.netlist.circuit import GROUND

__all__ = ["Candidates", "find_candidates", "state_name"]


def state_name(element: el.Capacitor | el.Inductor) -> str:
    """``v_C1`` for a capacitor, ``i_L1`` for an inductor (``v_X1.C1`` inside X1).

    A card spelled as ngspice spells a flattened element, ``C.X1.C1`` (the
    spelling of netc's SPICE export, ``netc.compiler.exporters.names``), is
    named after the element it stands for, ``v_X1.C1``: an exported netlist
    has the states of the original. (`Candidates.names` keeps the card's own
    name where that would repeat another state's.)
    """
    if isinstance(element, el.Capacitor):
        return "v_" + unflattened_name(element.name, "C")
    return "i_" + unflattened_name(element.name, "L")


def _own_name(element: el.Capacitor | el.Inductor) -> str:
    return ("v_" if isinstance(element, el.Capacitor) else "i_") + element.name


def _definition(element: el.Capacitor | el.Inductor, name: str) -> str:
    """What the state ``name`` of ``element`` is, in the circuit's signals."""
    if isinstance(element, el.Inductor):
        return f"{name} = i({element.name}), from {element.n_pos} to {element.n_neg}"
    plus, minus = element.n_pos, element.n_neg
    if minus == GROUND:
        voltage = f"v({plus})"
    elif plus == GROUND:
        voltage = f"-v({minus})"
    else:
        voltage = f"v({plus}) - v({minus})"
    return f"{name} = {voltage}"


@dataclass(frozen=True, eq=False)
class Candidates:
    """The capacitors and inductors that may be states, in netlist order.

    Elements of zero value are left out (a zero capacitor is an open, a zero
    inductor a short); ``zero_valued`` lists them.
    """

    elements: tuple[el.Capacitor | el.Inductor, ...]
    P: sp.csr_array
    M: sp.csr_array
    zero_valued: tuple[el.Capacitor | el.Inductor, ...]

    @cached_property
    def names(self) -> tuple[str, ...]:
        """The state name of each candidate (`state_name`), unique: a card ``C.X1.C1`` beside an element
        ``X1.C1`` keeps its own name, ``v_C.X1.C1``."""
        names = [state_name(e) for e in self.elements]
        counts = Counter(name.lower() for name in names)
        if len(counts) == len(names):
            return tuple(names)
        return tuple(n if counts[n.lower()] == 1 else _own_name(e) for n, e in zip(names, self.elements))

    @cached_property
    def definitions(self) -> tuple[str, ...]:
        return tuple(_definition(e, name) for e, name in zip(self.elements, self.names))

    def __len__(self) -> int:
        return len(self.elements)


def find_candidates(index: Unknowns, E: sp.csr_array) -> Candidates:
    """The candidate states of the circuit of ``index`` with their P and M matrices.

    M is read off the stamped dynamic matrix E: the capacitances, and the
    inductance block (self and mutual) of the inductor branch rows.
    """
    dynamic = index.of(el.Capacitor, el.Inductor)
    chosen = tuple(e for e in dynamic if e.value != 0)
    zero = tuple(e for e in dynamic if e.value == 0) if len(chosen) < len(dynamic) else ()
    q = len(chosen)
    is_capacitor = np.fromiter((type(e) is el.Capacitor for e in chosen), bool, q)
    caps, coils = np.flatnonzero(is_capacitor), np.flatnonzero(~is_capacitor)
    cap_elements = [chosen[i] for i in caps]
    plus, minus = index.nodes(cap_elements, "n_pos"), index.nodes(cap_elements, "n_neg")
    branches = index.branches([chosen[i] for i in coils])
    rows = np.concatenate([caps[plus >= 0], caps[minus >= 0], coils])
    cols = np.concatenate([plus[plus >= 0], minus[minus >= 0], branches])
    vals = np.concatenate([np.ones((plus >= 0).sum()), -np.ones((minus >= 0).sum()), np.ones(coils.size)])
    P = csr(vals, rows, cols, (q, index.size))
    E = E.tocsr()
    coil_of = np.full(index.size, -1)
    coil_of[branches] = np.arange(coils.size)
    row, col = np.repeat(np.arange(index.size), np.diff(E.indptr)), E.indices
    inside = (coil_of[row] >= 0) & (coil_of[col] >= 0)  # the inductance block E[branches][:, branches]
    capacitance = np.fromiter((e.capacitance for e in cap_elements), dtype=float, count=len(cap_elements))
    M = csr(
        np.concatenate([capacitance, E.data[inside]]),
        np.concatenate([caps, coils[coil_of[row[inside]]]]),
        np.concatenate([caps, coils[coil_of[col[inside]]]]),
        (q, q),
    )
    return Candidates(chosen, P, M, zero)
