"""The first- and second-order factors of a symbolic denominator: tau, omega_n, zeta and Q in letters.

The denominator (a polynomial in s whose coefficients are sums of products of
the symbols) is factored over the integers with the symbols as variables;
a factor of degree one, a1 s + a0, has the time constant tau = a1/a0 (a pole
at -1/tau), one of degree two, a2 s^2 + a1 s + a0, the natural frequency
omega_n = sqrt(a0/a2), the damping ratio zeta = a1 / (2 sqrt(a0 a2)) and the
quality factor Q = sqrt(a0 a2) / a1 = 1 / (2 zeta). Large denominators are
not factored (multivariate factorization costs more than it tells).
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy

from .laplace import s

__all__ = ["Factor", "denominator_factors", "FACTOR_LIMIT"]

#: denominators with more terms than this are not factored
FACTOR_LIMIT = 300


@dataclass(frozen=True)
class Factor:
    """One factor of the denominator with its multiplicity and what it says (names -> expressions)."""

    factor: sympy.Expr
    multiplicity: int
    degree: int
    parameters: dict[str, sympy.Expr]

    def to_json(self, text) -> dict:
        return {
            "factor": text(self.factor),
            "multiplicity": self.multiplicity,
            "order": self.degree,
            **{name: text(value) for name, value in self.parameters.items()},
        }


def _parameters(poly: sympy.Poly) -> dict[str, sympy.Expr]:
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


def denominator_factors(value) -> list[Factor] | None:
    """The factors of a `SymbolicValue`'s denominator in s (constant factors left out), or None when it is
    nested or too large to factor."""
    if value.coefficients is None or sum(len(c) for c in value.coefficients.den) > FACTOR_LIMIT:
        return None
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
        parameters = _parameters(normalized) if poly.degree() <= 2 else {}
        found.append(Factor(normalized.as_expr(), int(multiplicity), poly.degree(), parameters))
    return found
