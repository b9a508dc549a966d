"""Candidate states: every capacitor voltage and inductor current, as rows over the MNA unknowns.

``P`` maps the unknowns to the candidates (q = P x: v(n+) - v(n-) for a
capacitor, the branch current for an inductor) and ``M`` holds the
capacitances and the inductance matrix, so that the dynamic part of the MNA
equations is  E = P^T M P.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.sparse as sp

from netlist import elements as el
from netlist.circuit import GROUND, Circuit

from .unknowns import GROUND_INDEX, Unknowns

__all__ = ["Candidates", "find_candidates", "state_name"]


def state_name(element: el.Capacitor | el.Inductor) -> str:
    """``v_C1`` for a capacitor, ``i_L1`` for an inductor (``v_X1.C1`` inside X1)."""
    return ("v_" if isinstance(element, el.Capacitor) else "i_") + element.name


def _definition(element: el.Capacitor | el.Inductor) -> str:
    if isinstance(element, el.Inductor):
        return f"i_{element.name} = i({element.name}), from {element.n_pos} to {element.n_neg}"
    plus, minus = element.n_pos, element.n_neg
    if minus == GROUND:
        voltage = f"v({plus})"
    elif plus == GROUND:
        voltage = f"-v({minus})"
    else:
        voltage = f"v({plus}) - v({minus})"
    return f"v_{element.name} = {voltage}"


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
        return tuple(state_name(e) for e in self.elements)

    @cached_property
    def definitions(self) -> tuple[str, ...]:
        return tuple(_definition(e) for e in self.elements)

    def __len__(self) -> int:
        return len(self.elements)


def find_candidates(circuit: Circuit, index: Unknowns) -> Candidates:
    """The candidate states of ``circuit`` with their P and M matrices."""
    dynamic = [e for e in circuit.elements if isinstance(e, (el.Capacitor, el.Inductor))]
    chosen = tuple(e for e in dynamic if e.value != 0)
    zero = tuple(e for e in dynamic if e.value == 0)
    position = {e.name.lower(): i for i, e in enumerate(chosen)}
    rows, cols, vals = [], [], []
    for i, e in enumerate(chosen):
        if isinstance(e, el.Capacitor):
            for node, sign in ((e.n_pos, 1.0), (e.n_neg, -1.0)):
                if (column := index.node(node)) != GROUND_INDEX:
                    rows.append(i), cols.append(column), vals.append(sign)
        else:
            rows.append(i), cols.append(index.branch(e.name)), vals.append(1.0)
    q = len(chosen)
    P = sp.csr_array(sp.coo_array((vals, (rows, cols)), shape=(q, index.size)))
    m_rows = list(range(q))
    m_vals = [e.value for e in chosen]
    m_cols = list(range(q))
    for k in circuit.elements:
        if isinstance(k, el.MutualInductance):
            a, b = position.get(k.inductor1.lower()), position.get(k.inductor2.lower())
            if a is None or b is None:
                continue
            mutual = k.coupling * np.sqrt(chosen[a].value * chosen[b].value)
            m_rows += [a, b]
            m_cols += [b, a]
            m_vals += [mutual, mutual]
    M = sp.csr_array(sp.coo_array((m_vals, (m_rows, m_cols)), shape=(q, q)))
    return Candidates(chosen, P, M, zero)
