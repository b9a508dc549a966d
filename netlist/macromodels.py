"""Built-in elements read as a few primitive ones: the single-pole op-amp, the ideal
transformer and the gyrator.

``Ename out+ out- opamp in+ in- A0 GBW=F [ROUT=R]`` is an op-amp whose gain
falls with one pole, A(s) = A0 / (1 + s/wp) with wp = 2 pi GBW / A0 (so that
|A| crosses 1 near GBW), behind an optional output resistance. It becomes
the textbook macromodel, every part named after the op-amp::

    E1.Gm  out- -> E1.p   VCCS, gm = A0 S, sensing v(in+, in-)
    E1.Rp  E1.p - out-    1 ohm
    E1.Cp  E1.p - out-    A0 / (2 pi GBW) F: the pole's state v_E1.Cp
    E1     E1.o - out-    VCVS of gain 1 sensing v(E1.p, out-)  (E1.o is out+ without ROUT)
    E1.Rout E1.o - out+   ROUT

so v(E1.p, out-) = gm Rp v(in+, in-) / (1 + s Rp Cp) = A(s) v(in+, in-) exactly,
and every analysis (ac, tran, compile, tf) sees the same circuit. The
output source keeps the op-amp's name, so i(E1) is the output current.
Rp = 1 ohm keeps the internal values near unity whatever the circuit's
impedance level; the model is referenced to out-, as the op-amp's output is.

``Ename p+ p- transformer s+ s- N`` becomes the textbook pair: the VCVS
``E1`` (v(p+, p-) = N v(s+, s-)) and the CCCS ``E1.F`` from s- to s+ of gain
N, driven by i(E1), so that i_s = -N i_p (each port's current flowing into
its first node). ``Gname 1+ 1- gyrator 2+ 2- R`` becomes two VCCSs: ``G1``
(i1 = v2 / R) and ``G1.2`` (i2 = -v1 / R). Both keep the element's name on
the first part, and run after the references are checked: the F source's
control is the E source itself, a branch current SPICE (and ngspice) keep.
"""

from __future__ import annotations

import math

from .diagnostics import NetlistError
from .element_store import classes_of
from .elements import CCCS, VCCS, VCVS, Capacitor, Element, Gyrator, IdealTransformer, OpAmp, Resistor
from .laplace import LaplaceCurrent, LaplaceVoltage, expand_laplace

__all__ = ["expand_macromodels"]


def expand_macromodels(elements: list[Element], spelling: dict[str, str]) -> list[Element]:
    """``elements`` with every op-amp that has GBW= or ROUT=, ideal transformer and gyrator
    replaced by its macromodel.

    The internal nodes are added to ``spelling`` (lower-case name -> spelling).

    Raises
    ------
    NetlistError
        At the op-amp's card when GBW= or ROUT= is not positive or GBW= is
        given without a finite gain A0; at a transformer's or gyrator's card
        when its value is zero or not finite.
    """
    if _MAYBE_EXPANDED.isdisjoint(classes_of(elements)) or not any(_expanded(e) for e in elements):
        return elements
    expanded: list[Element] = []
    for element in elements:
        if not _expanded(element):
            expanded.append(element)
            continue
        if isinstance(element, (LaplaceVoltage, LaplaceCurrent)):
            parts = expand_laplace(element)
        elif type(element) is OpAmp:
            parts = _single_pole(element)
        elif type(element) is IdealTransformer:
            parts = _transformer(element)
        else:
            parts = _gyrator(element)
        for part in parts:
            for node in (part.n_pos, part.n_neg):
                spelling.setdefault(node.lower(), node)
        expanded.extend(parts)
    return expanded


#: the classes `_expanded` may answer True for (a quick look before the element-by-element one)
_MAYBE_EXPANDED = frozenset({IdealTransformer, Gyrator, LaplaceVoltage, LaplaceCurrent, OpAmp})


def _expanded(element: Element) -> bool:
    """Whether ``element`` is read as its macromodel."""
    kind = type(element)
    return (
        kind is IdealTransformer
        or kind is Gyrator
        or kind is LaplaceVoltage
        or kind is LaplaceCurrent
        or (kind is OpAmp and (element.gbw is not None or element.rout is not None))
    )


def _transformer(xf: IdealTransformer) -> list[Element]:
    name, span = xf.name, xf.span
    if not (xf.ratio != 0 and math.isfinite(xf.ratio)):
        raise NetlistError.at(span, f"{name}: the turns ratio {xf.ratio:g} must be finite and not zero",
                              "a ratio of 0 shorts the primary and opens the secondary: write those instead")  # fmt: skip
    return [
        VCVS(name, xf.n_pos, xf.n_neg, xf.s_pos, xf.s_neg, xf.ratio, span=span),
        CCCS(f"{name}.F", xf.s_neg, xf.s_pos, name, xf.ratio, span=span),
    ]


def _gyrator(gy: Gyrator) -> list[Element]:
    name, span = gy.name, gy.span
    if not (gy.resistance != 0 and math.isfinite(gy.resistance)):
        raise NetlistError.at(span, f"{name}: the gyration resistance {gy.resistance:g} must be finite and not zero",
                              "a gyrator of 0 ohm would short both ports together")  # fmt: skip
    g = 1.0 / gy.resistance
    return [
        VCCS(name, gy.n_pos, gy.n_neg, gy.p2_pos, gy.p2_neg, g, span=span),  # draws g v2 into 1+
        VCCS(f"{name}.2", gy.p2_pos, gy.p2_neg, gy.n_pos, gy.n_neg, -g, span=span),
    ]


def _single_pole(amp: OpAmp) -> list[Element]:
    name, span, out_neg = amp.name, amp.span, amp.n_neg
    if amp.gain is None:
        raise NetlistError.at(span, f"{name}: GBW= and ROUT= need the op-amp's open-loop gain A0",
                              f"write the gain before them: {name} {amp.n_pos} {amp.n_neg} opamp {amp.in_pos} "
                              f"{amp.in_neg} 1e5 ...")  # fmt: skip
    for key, value in (("GBW", amp.gbw), ("ROUT", amp.rout)):
        if value is not None and not (value > 0 and math.isfinite(value)):
            raise NetlistError.at(span, f"{name}: {key}={value:g} must be positive and finite",
                                  f"leave {key}= out for an op-amp without it")  # fmt: skip
    output = amp.n_pos if amp.rout is None else f"{name}.o"
    parts: list[Element] = []
    if amp.gbw is None:
        parts.append(VCVS(name, output, out_neg, amp.in_pos, amp.in_neg, amp.gain, span=span))
    else:
        pole = f"{name}.p"
        parts += [
            VCCS(f"{name}.Gm", out_neg, pole, amp.in_pos, amp.in_neg, amp.gain, span=span),
            Resistor(f"{name}.Rp", pole, out_neg, 1.0, span=span),
            Capacitor(f"{name}.Cp", pole, out_neg, amp.gain / (2 * math.pi * amp.gbw), span=span),
            VCVS(name, output, out_neg, pole, out_neg, 1.0, span=span),
        ]
    if amp.rout is not None:
        parts.append(Resistor(f"{name}.Rout", output, amp.n_pos, amp.rout, span=span))
    return parts
