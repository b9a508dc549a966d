"""Products of powers of symbols and of sums, and sums of such products, written as SymPy's ``str`` writes them.

tau, omega_n, zeta and Q of a denominator's factor are products: a
rational number times powers (integer or half-integer) of element symbols
and of expanded polynomials in them, ``sqrt(C2)*(R1 + R2)/(2*sqrt(C1))``.
`Product` holds one with its factors combined as SymPy's ``Mul`` combines
them (equal bases add their exponents; a number times one sum is that sum
with its terms scaled), and writes it in the order SymPy sorts the factors
of a product (numbers, then symbols by name, then sums by their sort key).
`sum_text` writes a sum of products with its terms in SymPy's order
(lexicographic in the sorted bases, highest first). A sum inside is a
`polynomials.Terms`, written by ``Terms.text`` in that order too.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

from .meanings import Name, Power
from .polynomials import Terms

__all__ = ["Product", "sum_text"]

_NUMBER, _SYMBOL, _MUL, _ADD = (1, 0, "Number"), (2, 0, "Symbol"), (3, 0, "Mul"), (3, 1, "Add")


def _number_key(value) -> tuple:
    return (_NUMBER, (0, ()), (), value)


def _symbol_key(name: str, exponent=1, coefficient=1) -> tuple:
    return (_SYMBOL, (1, (name,)), _number_key(exponent), coefficient)


def _term_key(names: list[tuple[str, int]], coefficient) -> tuple:
    """SymPy's sort key of ``coefficient * prod(name ** exponent)`` (``names`` sorted by name)."""
    if not names:
        return _number_key(coefficient)
    if len(names) == 1:
        return _symbol_key(*names[0], coefficient)
    return (_MUL, (len(names), tuple(_symbol_key(n, e) for n, e in names)), _number_key(1), coefficient)


@dataclass(frozen=True, eq=False)
class _Sum:
    """An expanded polynomial in the symbols (a `Terms` without negative exponents), as a base of a product."""

    terms: Terms
    key: tuple = field(init=False)

    def __post_init__(self):
        object.__setattr__(self, "key", tuple(sorted(self.terms.terms.items())))

    def sort_key(self, exponent) -> tuple:
        names = [m.symbol.name for m in self.terms.variables.meanings]
        keys = tuple(
            _term_key([(names[i], e) for i, e in sorted(enumerate(m), key=lambda p: names[p[0]]) if e], c)
            for m, c in self.terms.lex_sorted()
        )
        return (_ADD, (len(keys), keys), _number_key(exponent), 1)

    def text(self) -> str:
        return self.terms.text(lex=True)


def _exponent_text(exponent: Fraction) -> str:
    return str(exponent.numerator) if exponent.denominator == 1 else f"({exponent.numerator}/{exponent.denominator})"


def _power_text(base, exponent: Fraction, *, alone: bool) -> str:
    """``base ** exponent`` (exponent positive) as a factor of a product (``alone``: the whole product)."""
    if isinstance(base, Name):
        return Power(base, exponent).text(1)
    if exponent == 1:
        return base.text() if alone else f"({base.text()})"
    if exponent == Fraction(1, 2):
        return f"sqrt({base.text()})"
    return f"({base.text()})**{_exponent_text(exponent)}"


@dataclass(frozen=True)
class Product:
    """``coefficient * prod(base ** exponent)``: bases are symbols (`Name`) or sums (`_Sum`), exponents nonzero.

    A number times a single sum is kept as the scaled sum (SymPy distributes it).
    """

    coefficient: Fraction
    powers: tuple  # ((base, exponent), ...), each base once

    @classmethod
    def of(cls, coefficient, powers) -> Product:
        combined: dict = {}
        for base, exponent in powers:
            key = base if isinstance(base, Name) else base.key
            old = combined.get(key, (base, Fraction(0)))
            combined[key] = (old[0], old[1] + Fraction(exponent))
        powers = tuple(p for p in combined.values() if p[1] != 0)
        coefficient = Fraction(coefficient)
        if coefficient not in (0, 1) and len(powers) == 1 and isinstance(powers[0][0], _Sum) and powers[0][1] == 1:
            terms = powers[0][0].terms
            scaled = Terms(terms.variables, {m: c * coefficient for m, c in terms.terms.items()})
            return cls(Fraction(1), ((_Sum(scaled), Fraction(1)),))
        return cls(coefficient, powers)

    @classmethod
    def polynomial(cls, terms: Terms) -> Product:
        """A polynomial in the symbols (no negative exponents): its monomial's powers, or the sum as one base."""
        if len(terms) != 1:
            return cls.of(1, [(_Sum(terms), 1)])
        ((monomial, coefficient),) = terms.terms.items()
        meanings = terms.variables.meanings
        return cls.of(coefficient, [(meanings[i].symbol, e) for i, e in enumerate(monomial) if e])

    def __mul__(self, other: Product) -> Product:
        return Product.of(self.coefficient * other.coefficient, self.powers + other.powers)

    def __pow__(self, exponent) -> Product:
        """An integer power, or a square root (every factor taken as positive; see `root_allowed`)."""
        exponent = Fraction(exponent)
        coefficient = self.coefficient**exponent if exponent.denominator == 1 else _square_root(self.coefficient)
        return Product.of(coefficient, [(b, e * exponent) for b, e in self.powers])

    def root_allowed(self) -> bool:
        """Whether SymPy takes this product's square root factor by factor: a square number and at most one
        factor not known positive, a sum to a positive power (the root of its inverse would stay whole)."""
        unknown = [(b, e) for b, e in self.powers if not _positive(b)]
        return _square_root(self.coefficient) is not None and (
            not unknown or (len(unknown) == 1 and isinstance(unknown[0][0], _Sum) and unknown[0][1] > 0)
        )

    def is_one(self) -> bool:
        return self.coefficient == 1 and not self.powers

    def _ordered(self) -> list:
        def key(power):
            base, exponent = power
            return _symbol_key(base.name, exponent) if isinstance(base, Name) else base.sort_key(exponent)

        return sorted(self.powers, key=key)

    def monomial(self, gens: list) -> tuple:
        """The exponents over ``gens`` (bases, as `sum_text` orders them)."""
        exponents = {(b if isinstance(b, Name) else b.key): e for b, e in self.powers}
        return tuple(exponents.get(g if isinstance(g, Name) else g.key, 0) for g in gens)

    def text(self) -> str:
        """As ``str()`` of the SymPy product (``StrPrinter._print_Mul``)."""
        ordered = self._ordered()
        if self.coefficient == 0:
            return "0"
        sign = "-" if self.coefficient < 0 else ""
        c = abs(self.coefficient)
        alone = len(ordered) == 1 and c == 1
        if alone and sign == "" and ordered[0][1] < 0 and ordered[0][1] not in (-1, Fraction(-1, 2)):
            base, exponent = ordered[0]  # a power alone: SymPy writes C1**(-2), not 1/C1**2
            return f"{_power_text(base, Fraction(1), alone=False)}**({exponent.numerator}" + (
                f"/{exponent.denominator})" if exponent.denominator != 1 else ")"
            )
        upper = ([str(c.numerator)] if c.numerator != 1 else []) + [
            _power_text(b, e, alone=alone) for b, e in ordered if e > 0
        ]
        lower = ([str(c.denominator)] if c.denominator != 1 else []) + [
            _power_text(b, -e, alone=False) for b, e in ordered if e < 0
        ]
        top = "*".join(upper or ["1"])
        if not lower:
            return sign + top
        return sign + top + "/" + (lower[0] if len(lower) == 1 else "(" + "*".join(lower) + ")")


def _positive(base) -> bool:
    if isinstance(base, Name):
        return base.positive
    meanings = base.terms.variables.meanings
    return all(c > 0 for c in base.terms.terms.values()) and all(meanings[i].symbol.positive for i in base.terms.used)


def _square_root(value: Fraction) -> Fraction | None:
    from math import isqrt

    if value < 0:
        return None
    p, q = isqrt(value.numerator), isqrt(value.denominator)
    return Fraction(p, q) if p * p == value.numerator and q * q == value.denominator else None


def sum_text(products: list[Product]) -> str:
    """A sum of products (each of positive coefficient, integer exponents) as SymPy's ``str`` writes it."""
    bases: dict = {}
    for p in products:
        for b, _ in p.powers:
            bases[b if isinstance(b, Name) else b.key] = b
    gens = sorted(bases.values(), key=lambda b: _symbol_key(b.name) if isinstance(b, Name) else b.sort_key(1))
    ordered = sorted(products, key=lambda p: p.monomial(gens), reverse=True)
    return " + ".join(p.text() for p in ordered)
