"""The symbolic differential equation Q(D) y = P(D) x: the numeric equation's, with coefficients in letters.

Q and P come from the symbolic H(s) = P/Q in lowest terms, Q made monic
(``y'' + (R/L) y' + 1/(L C) y = 1/(L C) x``), as ``netc.compiler.lti.ode``
writes the numeric equation. When the numeric equation keeps factors the
initial state excites beyond H's poles, its order is higher than H's: the
symbolic equation is then H's own, and says so.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy

from netc.compiler.circuit_ode import circuit_ode

from .printing import expression_text
from .transfer import symbolic_transfer_functions

__all__ = ["SymbolicODE", "symbolic_ode"]


@dataclass(frozen=True)
class SymbolicODE:
    """Q(D) y = P(D) x with Q monic: ``q`` and ``p`` in descending powers of D, as SymPy expressions."""

    q: tuple[sympy.Expr, ...]
    p: tuple[sympy.Expr, ...]
    symbols: tuple[str, ...]
    notes: tuple[str, ...] = ()

    def text(self) -> str:
        """``y'' + (R1/L1) y' + ... = ...``: the equation in letters."""

        def applied(coefficients, name: str) -> str:
            degree = len(coefficients) - 1
            terms = []
            for k, c in enumerate(coefficients):
                if c == 0:
                    continue
                d = degree - k
                derivative = name + ("'" * d if d <= 3 else f"^({d})")
                terms.append(derivative if c == 1 else f"({expression_text(c)})*{derivative}")
            return " + ".join(terms) or "0"

        return f"{applied(self.q, 'y')} = {applied(self.p, 'x')}"

    def to_json(self) -> dict:
        return {
            "q": [expression_text(c) for c in self.q],
            "p": [expression_text(c) for c in self.p],
            "symbols": list(self.symbols),
            "equation": self.text(),
            "notes": list(self.notes),
        }


def symbolic_ode(circuit, *, input=None, output=None, symbols=None):
    """``(equation, ode)``: the numeric ``DifferentialEquation`` and its `SymbolicODE`.

    Raises
    ------
    CircuitError
        As ``circuit_ode`` and ``symbolic_transfer_functions`` do.
    """
    equation = circuit_ode(circuit, input=input, output=output)
    if not equation.input:
        raise_no_input()
    (h,) = symbolic_transfer_functions(circuit, inputs=[equation.input], outputs=[equation.output], symbols=symbols)
    if h.is_nested:
        from netc.netlist.diagnostics import CircuitError

        raise CircuitError.at(
            None, "this circuit's symbolic transfer function is too large for a differential equation"
        )
    lead = h.den[0]
    q = tuple(sympy.cancel(c / lead) for c in h.den)
    p = tuple(sympy.cancel(c / lead) for c in h.num)
    notes = ()
    if equation.degree != len(q) - 1:
        notes = (
            f"the numeric equation has order {equation.degree}: it keeps modes the initial state excites "
            f"beyond H's {len(q) - 1} poles; this is H's own equation",
        )
    return equation, SymbolicODE(q, p, h.symbols, notes)


def raise_no_input():
    from netc.netlist.diagnostics import CircuitError

    raise CircuitError.at(None, "the circuit has no independent source: its equation has no input to keep symbolic")
