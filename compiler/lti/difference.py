"""The difference equation of a discrete transfer function, written out."""

from __future__ import annotations

import numpy as np

__all__ = ["difference_equation"]


def _term(coefficient: float, name: str, delay: int, digits: int, first: bool) -> str:
    sign = "-" if coefficient < 0 else "+"
    magnitude = f"{abs(coefficient):.{digits}g}"
    signal = f"{name}[k]" if delay == 0 else f"{name}[k-{delay}]"
    body = signal if magnitude == "1" else f"{magnitude} {signal}"
    if first:
        return f"-{body}" if sign == "-" else body
    return f"{sign} {body}"


def difference_equation(num, den, *, output: str = "y", input: str = "u", digits: int = 6) -> str:
    """``y[k] = -a1 y[k-1] - ... + b0 u[k] + b1 u[k-1] + ...`` for G(z) = num(z)/den(z).

    Parameters
    ----------
    num, den : coefficients in descending powers of z (den[0] != 0)
    output, input : the names written for y and u
    digits : significant digits of each coefficient

    Examples
    --------
    >>> print(difference_equation([10, -5], [1, -0.9], output="u", input="e"))
    u[k] = 0.9 u[k-1] + 10 e[k] - 5 e[k-1]
    """
    num = np.atleast_1d(np.asarray(num, dtype=float))
    den = np.atleast_1d(np.asarray(den, dtype=float))
    lead = den[0]
    order = max(den.size, num.size) - 1
    a = np.concatenate([den, np.zeros(order + 1 - den.size)]) / lead if den.size < order + 1 else den / lead
    b = np.concatenate([np.zeros(order + 1 - num.size), num]) / lead
    terms = [(-a[i], output, i) for i in range(1, order + 1)] + [(b[i], input, i) for i in range(order + 1)]
    terms = [t for t in terms if t[0] != 0]
    if not terms:
        return f"{output}[k] = 0"
    body = " ".join(_term(c, name, delay, digits, k == 0) for k, (c, name, delay) in enumerate(terms))
    return f"{output}[k] = {body}"
