r"""Numbers, signed sums, polynomials and their factors, as text and as LaTeX, with one precision rule.

The rule: ten significant digits, no exponent where none is needed, and
``-0`` written ``0`` (``1.414213562``, ``-2``, ``1e-06``). Everything netc
shows a person goes through ``number``; data for programs (JSON, MATLAB,
Modelica) keeps every digit (``netc.compiler.exporters.numbers.exact``).

A report writes in a ``Notation``: ``TEXT`` (``2 s^2 + 3 s``, factors
``(s + 1) (s + 2)``) or ``LATEX`` (``2\,s^{2} + 3\,s``, ``10^{-6}`` for
``1e-06``). One joiner, ``signed_sum``, writes every sum of terms: a zero
coefficient is left out, a coefficient that reads 1 is left out before what
it multiplies, and the signs go between the terms (``-v_C1 - 3 i_L1 + V1``).

Examples
--------
>>> polynomial([1, 3, 2])
's^2 + 3 s + 2'
>>> polynomial([1, 3, 2], "D", LATEX)
'D^{2} + 3\\,D + 2'
>>> factors([-2, -1, -1 + 2j, -1 - 2j])
'(s + 2) (s + 1) (s^2 + 2 s + 5)'
>>> signed_sum([(-1, "v_C1"), (-3, "i_L1"), (1, "V1")])
'-v_C1 - 3 i_L1 + V1'
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from netc.compiler.lti.roots import group_roots

__all__ = [
    "DIGITS",
    "Notation",
    "TEXT",
    "LATEX",
    "number",
    "numbers",
    "complex_number",
    "signed_sum",
    "polynomial",
    "factor",
    "factor_list",
    "factors",
    "lone_factor",
]

#: the significant digits of every number a report shows
DIGITS = 10
#: `number`'s format specification, built once (a report may write tens of thousands of numbers)
_FORMAT = f".{DIGITS}g"


def number(x: float) -> str:
    """``x`` to ``DIGITS`` significant digits, without an exponent where none is needed; -0 reads 0.

    >>> number(2 ** 0.5), number(-0.0), number(1e-6), number(50000000.00000017)
    ('1.414213562', '0', '1e-06', '50000000')
    """
    text = format(x, _FORMAT)
    return "0" if text in ("-0", "0") else text


def numbers(values) -> list[str]:
    """`number` of every entry of the 1-D ``values``, at list speed (a table of a million numbers).

    >>> numbers(np.array([2 ** 0.5, -0.0, 1e-6]))
    ['1.414213562', '0', '1e-06']
    """
    spelled = map(("{:" + _FORMAT + "}").format, np.asarray(values, dtype=float).reshape(-1).tolist())
    return ["0" if text == "-0" else text for text in spelled]


def complex_number(z: complex, *, conjugates: bool = False) -> str:
    """``-1 + 2j``; with ``conjugates``, the pair ``-1 ± 2j``; a real ``z`` as ``number`` writes it.

    >>> complex_number(-1 - 2j), complex_number(-1 + 2j, conjugates=True), complex_number(3 + 0j)
    ('-1 - 2j', '-1 ± 2j', '3')
    """
    z = complex(z)
    if z.imag == 0:
        return number(z.real)
    sign = "±" if conjugates else ("+" if z.imag > 0 else "-")
    return f"{number(z.real)} {sign} {number(abs(z.imag))}j"


def _latex_number(x: float) -> str:
    """``number`` in math mode: ``1e-06`` is ``10^{-6}``, ``2.5e+07`` is ``2.5 \\times 10^{7}``."""
    text = number(x)
    mantissa, exponent = text.partition("e")[::2]
    if not exponent:
        return text
    power = f"10^{{{int(exponent)}}}"
    if mantissa in ("1", "-1"):
        return mantissa[:-1] + power
    return rf"{mantissa} \times {power}"


@dataclass(frozen=True)
class Notation:
    """How a report writes numbers, products and powers.

    Attributes
    ----------
    number : writes one real number (``number``, or its LaTeX form)
    times : between a coefficient and what it multiplies (``" "``, ``"\\,"``)
    product : between the factors of a product (``" "``, ``"\\,"``)
    power_open, power_close : around an exponent (``s^2``, ``s^{2}``)
    """

    number: Callable[[float], str]
    times: str
    product: str
    power_open: str
    power_close: str

    def power(self, base: str, k: int) -> str:
        """``base`` to the ``k``-th power: ``""`` for k = 0, ``base`` for k = 1."""
        if k == 0:
            return ""
        return base if k == 1 else f"{base}^{self.power_open}{k}{self.power_close}"


#: plain text: ``2 s^2 + 3 s``
TEXT = Notation(number, " ", " ", "", "")
#: LaTeX math mode: ``2\,s^{2} + 3\,s``
LATEX = Notation(_latex_number, r"\,", r"\,", "{", "}")


def signed_sum(terms: Iterable[tuple[float, str]], notation: Notation = TEXT) -> str:
    """Coefficient-name pairs as one signed sum; ``"0"`` when every coefficient is zero.

    A name ``""`` is a constant term. A coefficient that reads 1 in the
    notation is left out before a name, so ``(-1, "x")`` is ``-x``.

    >>> signed_sum([(2, "y''"), (0, "y'"), (-1, "y"), (0.5, "")])
    "2 y'' - y + 0.5"
    """
    parts = []
    for coefficient, name in terms:
        if coefficient == 0:
            continue
        magnitude = notation.number(abs(coefficient))
        body = name if (magnitude == "1" and name) else (f"{magnitude}{notation.times}{name}" if name else magnitude)
        parts.append(("-" if coefficient < 0 else "+", body))
    if not parts:
        return "0"
    (sign, first), rest = parts[0], parts[1:]
    return ("-" if sign == "-" else "") + first + "".join(f" {s} {body}" for s, body in rest)


def polynomial(coefficients: Sequence[float], var: str = "s", notation: Notation = TEXT) -> str:
    """Coefficients in descending powers of ``var`` as a sum: ``[2, 0, -1]`` is ``2 s^2 - 1``.

    >>> polynomial([0.5, 0]), polynomial([-1]), polynomial([0, 0])
    ('0.5 s', '-1', '0')
    """
    degree = len(coefficients) - 1
    return signed_sum(((c, notation.power(var, degree - k)) for k, c in enumerate(coefficients)), notation)


def factor(root: complex, multiplicity: int = 1, var: str = "s", notation: Notation = TEXT) -> str:
    """The real factor of a root: ``s`` at 0, ``(s + 2)``, a complex pair's ``(s^2 + 2 s + 5)``; a power for a multiple root.

    >>> factor(-2), factor(0j, 2), factor(-1 + 2j, 1, "D")
    ('(s + 2)', 's^2', '(D^2 + 2 D + 5)')
    """
    root = complex(root)
    if root.imag == 0:
        body = var if root.real == 0 else f"({polynomial([1.0, -root.real], var, notation)})"
    else:
        body = f"({polynomial([1.0, -2.0 * root.real, abs(root) ** 2], var, notation)})"
    if multiplicity == 1:
        return body
    return f"{body}^{notation.power_open}{multiplicity}{notation.power_close}"


def factor_list(roots, var: str = "s", notation: Notation = TEXT) -> list[str]:
    """The real factors (``factor``) of the roots, multiple roots gathered (``group_roots``).

    A complex pair is written once, by its member with a positive imaginary part.
    """
    groups = group_roots(np.asarray(roots, dtype=complex))
    return [factor(root, k, var, notation) for root, k in groups if root.imag >= 0]


def factors(roots, var: str = "s", notation: Notation = TEXT) -> str:
    """The roots as a product of their real factors (``factor_list``)."""
    return notation.product.join(factor_list(roots, var, notation))


def lone_factor(parts: Sequence[str]) -> bool:
    """True when a product is one parenthesized factor, which a denominator writes without more parentheses."""
    return len(parts) == 1 and parts[0].startswith("(") and parts[0].endswith(")")
