"""Expanded coefficients: sums of rational multiples of monomials in the element symbols.

A symbolic transfer function's coefficients can have tens of thousands of
terms; building SymPy expressions of that size (and printing them) costs
seconds each. `Terms` keeps them as data, prints them in SymPy's own syntax,
evaluates them at numbers with numpy, and builds the SymPy expression only
when it is asked for (SymPy is imported then, not before). Exponents may be negative (after the denominator is
normalized by a monomial), printed as a quotient.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from fractions import Fraction
from functools import cached_property

import numpy as np

__all__ = ["Variables", "Terms"]


@dataclass(frozen=True, eq=False)
class Variables:
    """The variables of a family of `Terms`: what each stands for (`meanings.Power` or `meanings.Written`)."""

    meanings: tuple

    @cached_property
    def _powers(self) -> dict[tuple[int, int], str]:
        return {}

    @cached_property
    def order(self) -> tuple[int, ...]:
        """The variables in the order their names sort, the order SymPy writes the factors of a product."""
        names = [sorted(m.names) or [m.text(1)] for m in self.meanings]
        return tuple(sorted(range(len(self.meanings)), key=lambda k: names[k]))

    def power_text(self, variable: int, exponent: int) -> str:
        """``R1``, ``R1**2``, ``L1**(3/2)``: one variable's positive power as a factor of a product."""
        key = (variable, exponent)
        if key not in self._powers:
            self._powers[key] = self._power_text(variable, exponent)
        return self._powers[key]

    def _power_text(self, variable: int, exponent: int) -> str:
        text = self.meanings[variable].text(exponent)
        if any(ch in text for ch in "+-/ ") and not text.startswith("sqrt("):
            return f"({text})"
        return text


@dataclass(frozen=True, eq=False)
class Terms:
    """sum over monomials m of terms[m] * prod(variable_i ** m_i)."""

    variables: Variables
    terms: dict[tuple[int, ...], int | Fraction]

    def __bool__(self) -> bool:
        return bool(self.terms)

    def __len__(self) -> int:
        return len(self.terms)

    @cached_property
    def exponents(self) -> np.ndarray:
        """(terms, variables) integer array of the monomials, in the order of ``terms``."""
        width = len(self.variables.meanings)
        flat = itertools.chain.from_iterable(self.terms)
        return np.fromiter(flat, dtype=np.int64, count=len(self.terms) * width).reshape(len(self.terms), width)

    @cached_property
    def used(self) -> frozenset[int]:
        """The variables some term has a nonzero exponent of."""
        return frozenset(np.flatnonzero(np.any(self.exponents != 0, axis=0)).tolist())

    def monomial(self) -> tuple[tuple[int, ...], Fraction] | None:
        """(exponents, coefficient) when the sum is one term, else None."""
        if len(self.terms) != 1:
            return None
        return next(iter(self.terms.items()))

    def divided(self, exponents: tuple[int, ...], coefficient: int) -> Terms:
        """The sum divided by one monomial."""
        if coefficient == 1 and not any(exponents):
            return self
        coefficient = Fraction(coefficient)
        return Terms(
            self.variables,
            {tuple(a - b for a, b in zip(m, exponents)): c / coefficient for m, c in self.terms.items()},
        )

    def text(self, *, lex: bool = False) -> str:
        """The sum in SymPy's syntax, terms in a fixed order: higher total degree first (see `_sorted`), or with
        ``lex`` in the order SymPy's ``str`` writes them (`lex_sorted`)."""
        if not self.terms:
            return "0"
        parts = []
        order, power = self.variables.order, self.variables.power_text
        for monomial, coefficient in self.lex_sorted() if lex else self._sorted():
            ranked = [(i, monomial[i]) for i in order if monomial[i]]
            upper = [power(i, e) for i, e in ranked if e > 0]
            lower = [power(i, -e) for i, e in ranked if e < 0]
            sign = "-" if coefficient < 0 else "+"
            if isinstance(coefficient, int):
                numerator, denominator = abs(coefficient), 1
            else:
                numerator, denominator = abs(coefficient.numerator), coefficient.denominator
            top = ([str(numerator)] if numerator != 1 or not upper else []) + upper
            bottom = ([str(denominator)] if denominator != 1 else []) + lower
            body = "*".join(top)
            if bottom:
                body += "/" + (bottom[0] if len(bottom) == 1 else "(" + "*".join(bottom) + ")")
            parts.append((sign, body))
        text = ("-" if parts[0][0] == "-" else "") + parts[0][1]
        return text + "".join(f" {sign} {body}" for sign, body in parts[1:])

    def _sorted(self) -> list[tuple[tuple[int, ...], int | Fraction]]:
        """The terms by descending total degree, then by the list of (rank, -exponent) of their variables.

        The variables in rank order (``Variables.order``) compare as SymPy's
        sorted factor lists do: a variable present with exponent e counts -e; one
        absent counts after every exponent while a later variable is present (that
        list goes on with a higher rank) and before all of them when none is (that
        list has ended, and a shorter list comes first). numpy sorts the codes.
        """
        items = list(self.terms.items())
        order = list(self.variables.order)
        exponents = self.exponents[:, order]
        present = exponents != 0
        later = np.flip(np.cumsum(np.flip(present, axis=1), axis=1), axis=1) - present > 0
        big = int(np.abs(exponents).max(initial=0)) + 1
        codes = np.where(present, -exponents, np.where(later, big, -big))
        keys = [codes[:, k] for k in range(codes.shape[1] - 1, -1, -1)] + [-exponents.sum(axis=1)]
        return [items[k] for k in np.lexsort(keys).tolist()]

    def lex_sorted(self) -> list[tuple[tuple[int, ...], int | Fraction]]:
        """The terms as SymPy orders a sum's terms: exponents over the variables by name, lexicographically,
        highest first (``Expr.as_ordered_terms``)."""
        order = self.variables.order
        return sorted(self.terms.items(), key=lambda item: tuple(item[0][i] for i in order), reverse=True)

    def evaluate(self, values: np.ndarray) -> np.ndarray:
        """The sum at points: ``values`` (k, variables) complex -> (k,) complex."""
        if not self.terms:
            return np.zeros(values.shape[0], dtype=complex)
        exponents = self.exponents.astype(float)
        coefficients = np.array([float(c) for c in self.terms.values()])
        logs = np.log(np.asarray(values, dtype=complex))  # variables are nonzero at a check point
        # each monomial's log at each point; real and imaginary parts apart, as numpy's mixed-type matmul is slow
        monomials = np.exp(logs.real @ exponents.T + 1j * (logs.imag @ exponents.T))
        return monomials.real @ coefficients + 1j * (monomials.imag @ coefficients)

    @cached_property
    def expr(self):
        """The sum as a SymPy expression."""
        import sympy

        meanings = [m.expr() for m in self.variables.meanings]
        return sympy.Add(
            *(
                sympy.Rational(int(c.numerator), int(c.denominator))
                * sympy.Mul(*(meanings[i] ** e for i, e in enumerate(m) if e))
                for m, c in self.terms.items()
            )
        )
