"""Element values that are expressions of parameters, put in after the elimination.

The elimination runs over one generator per symbolic element value, the
parameters or not (a ladder's Bareiss fill is the same either way); a value
that is a rational function of the parameters, ``C1 = tau/R``, is then
substituted into N and D exactly: with ``g = n/d``, a polynomial of degree
``k`` in ``g`` times ``d**k`` is a polynomial again, so N/D stays a
quotient of polynomials in s, the kept generators and the parameters, and
`netc.compiler.symbolic.rational` cancels it as any other.
"""

from __future__ import annotations

from dataclasses import dataclass

from .ring import degree

__all__ = ["Substitution"]


@dataclass(frozen=True, eq=False)
class Substitution:
    """Old generators -> polynomials of the result ring, and the result ring's `SymbolTable`.

    Attributes
    ----------
    table : the `SymbolTable` of the result: s, the kept generators, then the parameters
    keep : old generator position -> its position in the result ring (s and the kept ones)
    images : old generator position -> (numerator, denominator) over the result ring's ZZ ring
    """

    table: object
    keep: dict[int, int]
    images: dict[int, tuple]

    def apply(self, num, den) -> tuple:
        """N/D over the elimination's ZZ ring as N'/D' over the result's, the images put in."""
        ring = self.table.ring
        if not num:
            return ring.zero, ring.one
        top, top_degrees = self._cleared(num)
        bottom, bottom_degrees = self._cleared(den)
        for i, (_, d) in self.images.items():
            extra = bottom_degrees[i] - top_degrees[i]
            if extra > 0:
                top = top * d**extra
            elif extra < 0:
                bottom = bottom * d ** (-extra)
        return top, bottom

    def _cleared(self, poly) -> tuple:
        """(poly * prod d_i**k_i with the images put in, {i: k_i}), k_i the degree of poly in generator i."""
        ring = self.table.ring
        degrees = {i: max(degree(poly, i), 0) for i in self.images}
        size = ring.ngens
        products: dict[tuple, list] = {}
        total: dict[tuple, int] = {}
        for monomial, coefficient in poly.terms():
            key = tuple(monomial[i] for i in self.images)
            image = products.get(key)
            if image is None:
                product = ring.one
                for (i, (n, d)), e in zip(self.images.items(), key):
                    product = product * n**e * d ** (degrees[i] - e)
                image = products[key] = list(product.terms())
            kept = [0] * size
            for i, j in self.keep.items():
                kept[j] = monomial[i]
            for exponents, c in image:
                m = tuple(a + b for a, b in zip(kept, exponents))
                total[m] = total.get(m, 0) + coefficient * c
        return ring.from_dict({m: c for m, c in total.items() if c}), degrees
