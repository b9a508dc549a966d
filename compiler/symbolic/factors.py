"""The first- and second-order factors of a symbolic denominator: tau, omega_n, zeta and Q in letters.

The denominator (a polynomial in s whose coefficients are sums of products of
the symbols) is factored over the integers with the symbols as variables;
a factor of degree one, a1 s + a0, has the time constant tau = a1/a0 (a pole
at -1/tau), one of degree two, a2 s^2 + a1 s + a0, the natural frequency
omega_n = sqrt(a0/a2), the damping ratio zeta = a1 / (2 sqrt(a0 a2)) and the
quality factor Q = sqrt(a0 a2) / a1 = 1 / (2 zeta). Each factor is written
divided by its lowest coefficient (the time-constant form). Large
denominators are not factored (multivariate factorization costs more than it
tells).

The factorization runs on python-flint (``fmpz_mpoly.factor``) and the
results are written as SymPy writes them (``products``), so the text report
needs no SymPy. Where SymPy would write a result in a way ``products`` does
not follow (several factors in s, negative coefficients, a root of a number
that is no square or of a factor of unknown sign, symbols standing for
expressions), the factors are computed with SymPy instead; the strings are the
same either way. A factor's SymPy expressions (``factor``, ``parameters``)
are built when asked for.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from fractions import Fraction
from functools import cached_property
from math import lcm as integer_lcm

from .meanings import Name, Power
from .polynomials import Terms, Variables
from .products import Product, sum_text
from .rational import Quotient
from .ring import degree, integer_ring, lcm

__all__ = ["Factor", "denominator_factors", "FACTOR_LIMIT"]

#: denominators with more terms than this are not factored
FACTOR_LIMIT = 300

_S = Name("s", False)


@dataclass(frozen=True)
class Factor:
    """One factor of the denominator with its multiplicity and what it says (names -> texts).

    Attributes
    ----------
    text : the factor in time-constant form, as SymPy writes it
    multiplicity, degree : its power in the denominator and its degree in s
    texts : ``tau`` or ``integrator`` (degree one), ``omega_n``, ``zeta`` and ``Q`` (degree two) -> text
    """

    text: str
    multiplicity: int
    degree: int
    texts: dict[str, str]
    expressions: Callable[[], tuple] = field(repr=False, compare=False)

    @cached_property
    def _sympy(self) -> tuple:
        return self.expressions()

    @property
    def factor(self):
        """The factor as a SymPy expression."""
        return self._sympy[0]

    @property
    def parameters(self) -> dict:
        """``texts``' names -> SymPy expressions."""
        return self._sympy[1]

    def to_json(self) -> dict:
        return {"factor": self.text, "multiplicity": self.multiplicity, "order": self.degree, **self.texts}


def denominator_factors(value) -> list[Factor] | None:
    """The factors of a `SymbolicValue`'s denominator in s (constant factors left out), or None when it is
    nested or too large to factor."""
    if value.coefficients is None or sum(len(c) for c in value.coefficients.den) > FACTOR_LIMIT:
        return None
    found = _flint_factors(value)
    return found if found is not None else _sympy_factors(value)


def _plain(coefficients) -> tuple[list, Variables] | None:
    """The denominator's coefficients over variables that are symbols to the first power (a root of L whose
    powers are all even becomes L), or None when some variable is none."""
    meanings = coefficients.variables.meanings
    if not all(isinstance(m, Power) and m.exponent in (1, Fraction(1, 2)) for m in meanings):
        return None
    parts = [p for c in coefficients.den for p in ((c.top, c.bottom) if isinstance(c, Quotient) else (c,))]
    roots = [k for k, m in enumerate(meanings) if m.exponent != 1]
    if any(m[k] % 2 for p in parts for m in p.terms for k in roots):
        return None  # an odd power of a root: SymPy's generator would be the root
    if not roots:
        return list(coefficients.den), coefficients.variables
    variables = Variables(tuple(Power(m.symbol) for m in meanings))

    def halved(terms: Terms) -> Terms:
        return Terms(variables, {tuple(e // 2 if k in roots else e for k, e in enumerate(m)): c
                                 for m, c in terms.terms.items()})  # fmt: skip

    den = [
        Quotient(halved(c.top), halved(c.bottom)) if isinstance(c, Quotient) else halved(c) for c in coefficients.den
    ]
    return den, variables


def _denominator(den, ring):
    """The denominator's coefficients over one common denominator: a polynomial over ZZ in (s, variables)."""
    width = ring.ngens - 1

    def fraction(terms: Terms):
        shift = [min(0, *(m[i] for m in terms.terms)) for i in range(width)]
        scale = integer_lcm(1, *(Fraction(c).denominator for c in terms.terms.values()))
        top = ring.from_dict({(0, *(e - d for e, d in zip(m, shift))): int(c * scale) for m, c in terms.terms.items()})
        return top, ring.from_dict({(0, *(-d for d in shift)): scale})

    parts = []
    for k, c in enumerate(den):
        if c:
            if isinstance(c, Quotient):  # (a / b) / (p / q)
                (a, b), (p, q) = fraction(c.top), fraction(c.bottom)
                parts.append((k, a * q, b * p))
            else:
                parts.append((k, *fraction(c)))
    common = ring.one
    for _, _, b in parts:
        common = lcm(common, b)
    s = ring.gens[0]
    total = ring.zero
    for k, a, b in parts:
        total += a * (common / b) * s**k
    return total


def _by_power(poly, ring) -> dict[int, object]:
    """s-power -> its coefficient (a polynomial in the variables, in ``ring``)."""
    grouped: dict[int, dict] = {}
    for m, c in poly.terms():
        grouped.setdefault(int(m[0]), {})[(0, *m[1:])] = int(c)
    return {k: ring.from_dict(v) for k, v in grouped.items()}


def _flint_factors(value) -> list[Factor] | None:
    """The factors on python-flint, or None where SymPy would write them otherwise than ``products`` does."""
    plain = _plain(value.coefficients)
    if plain is None:
        return None
    den, variables = plain
    ring = integer_ring(len(variables.meanings) + 1)
    _, factors = _denominator(den, ring).factor()
    found = [(f, int(m)) for f, m in factors if degree(f, 0) > 0]
    if not found:
        return []
    if len(found) > 1 or any(int(c) < 0 for c in found[0][0].coeffs()):
        return None  # several factors: SymPy's order of them; negative coefficients: its signs
    f, multiplicity = found[0]
    by_power = _by_power(f, ring)
    lowest = by_power[min(by_power)]

    def product(top, bottom) -> Product:
        g = top.gcd(bottom)
        top, bottom = top / g, bottom / g
        return _product(top, variables) * _product(bottom, variables) ** -1

    normalized = {k: product(c, lowest) for k, c in by_power.items()}
    texts = _parameters(normalized, by_power, product)
    if texts is None:
        return None
    text = sum_text([c * Product.of(1, [(_S, k)] if k else []) for k, c in normalized.items()])
    degree_ = max(by_power)
    return [Factor(text, multiplicity, degree_, texts, lambda: _sympy_pair(value))]


def _product(poly, variables) -> Product:
    return Product.polynomial(Terms(variables, {tuple(int(e) for e in m[1:]): int(c) for m, c in poly.terms()}))


def _parameters(c: dict[int, Product], f: dict, product) -> dict[str, str] | None:
    """tau (or integrator), or omega_n, zeta and Q, from the normalized coefficients ``c`` (None: use SymPy)."""
    order = max(c)
    if order > 2:
        return {}
    if order == 1:
        return {"tau": c[1].text()} if 0 in c else {"integrator": (c[1] ** -1).text()}
    if 0 not in c:
        return {}
    inverse = c[2] ** -1
    if not inverse.root_allowed():
        return None
    wn = inverse ** Fraction(1, 2)
    if 1 not in c:
        return {"omega_n": wn.text(), "zeta": "0"}
    two = Product.of(2, [])
    zeta = product(f[1], f[2]) * (two * wn) ** -1
    return {"omega_n": wn.text(), "zeta": zeta.text(), "Q": ((two * zeta) ** -1).text()}


def _sympy_pair(value) -> tuple:
    """(factor, parameters) in SymPy of the one factor the python-flint path wrote."""
    (only,) = _sympy_factors(value)
    return only.factor, only.parameters


def _sympy_parameters(poly) -> dict:
    import sympy

    coefficients = poly.all_coeffs()
    if poly.degree() == 1:
        a1, a0 = coefficients
        return {"tau": sympy.cancel(a1 / a0)} if a0 != 0 else {"integrator": sympy.cancel(1 / a1)}
    a2, a1, a0 = coefficients
    if a0 == 0:
        return {}
    wn = sympy.sqrt(sympy.cancel(a0 / a2))
    if a1 == 0:
        return {"omega_n": wn, "zeta": sympy.S.Zero}
    zeta = sympy.cancel(a1 / a2) / (2 * wn)
    return {"omega_n": wn, "zeta": zeta, "Q": 1 / (2 * zeta)}


def _sympy_factors(value) -> list[Factor]:
    """The factors with SymPy: ``factor_list`` of the denominator's numerator, each divided by its lowest
    coefficient."""
    import sympy

    from .laplace import s
    from .printing import expression_text

    denominator = sympy.together(sympy.Add(*(c * s**k for k, c in enumerate(reversed(value.den)))))
    top, _ = sympy.fraction(denominator)
    _, factors = sympy.factor_list(sympy.expand(top))
    found = []
    for factor, multiplicity in factors:
        if not factor.has(s):
            continue
        poly = sympy.Poly(factor, s)
        lowest = poly.EC()  # the constant term when there is one: the time-constant form
        normalized = sympy.Poly(sympy.expand(factor / (lowest if lowest != 0 else poly.LC())), s)
        parameters = _sympy_parameters(normalized) if poly.degree() <= 2 else {}
        expr = normalized.as_expr()
        texts = {name: expression_text(v) for name, v in parameters.items()}
        pair = (expr, parameters)
        found.append(Factor(expression_text(expr), int(multiplicity), poly.degree(), texts, lambda p=pair: p))
    return found
