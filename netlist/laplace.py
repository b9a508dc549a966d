"""LAPLACE controlled sources: ``E… LAPLACE {v(in)} {H(s)}`` and ``G… LAPLACE …`` (PSpice), as a rational model.

``Ename n+ n- LAPLACE {v(a[,b])} [=] {expression in s}`` is a voltage
source of value H(s) v(a, b); ``Gname`` the current H(s) v(a, b) from n+
through the source to n-. H is any expression of s that is a ratio of
polynomials — sums, products, quotients and whole powers of polynomial
factors, with ``.param`` values — optionally times pure delays
``exp(-s*T)``. It is read into numerator and denominator (descending
powers of s) when the element is built, in its instance's scope; an
improper H (more zeros than poles) is refused at the card.

The source is then read as primitive elements (`expand_laplace`, called by
`netc.netlist.macromodels`): H's controllable canonical form in the scaled
variable x = s tau (tau from the poles' geometric mean, so the
coefficients are near unity), whose states are the voltages of capacitors
of tau farads, ``v_E1.x1 ... v_E1.xN`` (x_{k+1} = tau x_k'), fed by VCCSs;
the output node ``E1.y`` holds y = b.x + d u behind 1 ohm; the source ``E1``
(a VCVS, so that ``i(E1)`` is its current) or ``G1`` (a VCCS) reads it. A
delay T becomes a matched line ``E1.T`` of that delay between ``E1.y`` and
the output, exact in ``ac`` and ``tran`` and Pade states under ``--pade``
(`netc.netlist.lines`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from .diagnostics import NetlistError, Span
from .elements import VCCS, VCVS, Capacitor, Element, Resistor, _TwoTerminal
from .lines import TransmissionLine

__all__ = ["LaplaceVoltage", "LaplaceCurrent", "rational_of", "expand_laplace"]


@dataclass(frozen=True, slots=True)
class _Laplace(_TwoTerminal):
    nc_pos: str
    nc_neg: str
    #: H(s) as (numerator, denominator, delay): coefficient tuples in descending powers of s, delay [s]
    transfer: tuple = ((1.0,), (1.0,), 0.0)

    @property
    def nodes(self) -> tuple[str, ...]:
        return (self.n_pos, self.n_neg, self.nc_pos, self.nc_neg)


@dataclass(frozen=True, slots=True)
class LaplaceVoltage(_Laplace):
    """``Ename n+ n- LAPLACE {v(nc+, nc-)} {H(s)}``: v(n+, n-) = H(s) v(nc+, nc-)."""

    kind: ClassVar[str] = "laplace_vcvs"


@dataclass(frozen=True, slots=True)
class LaplaceCurrent(_Laplace):
    """``Gname n+ n- LAPLACE {v(nc+, nc-)} {H(s)}``: the current H(s) v(nc+, nc-) from n+ through G to n-."""

    kind: ClassVar[str] = "laplace_vccs"


class _Rational:
    """num/den e^{-s delay}, numpy coefficient arrays in descending powers of s."""

    __slots__ = ("num", "den", "delay")

    def __init__(self, num, den=(1.0,), delay: float = 0.0):
        import numpy as np

        self.num, self.den, self.delay = (
            np.atleast_1d(np.asarray(num, float)),
            np.atleast_1d(np.asarray(den, float)),
            delay,
        )

    def constant(self) -> float | None:
        """Its value when it is a number (no s, no delay), else None."""
        import numpy as np

        n, d = np.trim_zeros(self.num, "f"), np.trim_zeros(self.den, "f")
        if self.delay == 0 and n.size <= 1 and d.size == 1:
            return float(n[0] / d[0]) if n.size else 0.0
        return None


def rational_of(expression, lookup, what: str) -> tuple[tuple, tuple, float]:
    """H(s) of a LAPLACE expression as (numerator, denominator, delay): ratio of polynomials, times e^{-s delay}.

    ``lookup`` gives a parameter's value (None: undefined). Common factors
    are not cancelled here: the model's minimal realization does that.

    Raises
    ------
    NetlistError
        At the offending place of the expression: an undefined name, a
        function of s other than exp(-s*T), a power of s that is not whole,
        a delay that does not multiply the whole expression, a denominator
        that is zero, or an improper H (more zeros than poles).
    """
    import numpy as np

    locate = expression.locate

    def fail(offset, message, hint=None):
        raise NetlistError.at(locate(offset or 0), f"{what}LAPLACE: {message}", hint)

    def walk(node) -> _Rational:
        tag = node[0]
        if tag == "num":
            return _Rational([node[1]])
        if tag == "name":
            if node[1] == "s":
                return _Rational([1.0, 0.0])
            value = lookup(node[1])
            if value is None:
                fail(node[2], f"{node[1]!r} is not a parameter", "H(s) may read s and .param values")
            return _Rational([value])
        if tag == "neg":
            inner = walk(node[1])
            return _Rational(-inner.num, inner.den, inner.delay)
        if tag in ("add", "sub"):
            a, b = walk(node[1]), walk(node[2])
            if a.delay != b.delay:
                fail(node[3], "a delay exp(-s*T) must multiply the whole expression",
                     "write H(s) exp(-s*T) with one T; a sum of delays has no rational form")  # fmt: skip
            sign = 1.0 if tag == "add" else -1.0
            num = np.polyadd(np.polymul(a.num, b.den), sign * np.polymul(b.num, a.den))
            return _Rational(num, np.polymul(a.den, b.den), a.delay)
        if tag == "mul":
            a, b = walk(node[1]), walk(node[2])
            return _Rational(np.polymul(a.num, b.num), np.polymul(a.den, b.den), a.delay + b.delay)
        if tag == "div":
            a, b = walk(node[1]), walk(node[2])
            if not np.any(b.num):
                fail(node[3], "division by zero")
            if b.delay:
                fail(node[3], "a delay cannot divide", "exp(s*T) would be a prediction: only exp(-s*T) multiplies")
            return _Rational(np.polymul(a.num, b.den), np.polymul(a.den, b.num), a.delay)
        if tag == "pow":
            base, exponent = walk(node[1]), walk(node[2]).constant()
            if exponent is None or exponent != int(exponent):
                fail(node[3], "a power must have a whole-number exponent", "write s^2, (1+s)^3 or 1/(1+s)^2")
            n = int(exponent)
            num, den = (base.num, base.den) if n >= 0 else (base.den, base.num)
            return _Rational(np.polynomial.polynomial.polypow(num[::-1], abs(n))[::-1],
                             np.polynomial.polynomial.polypow(den[::-1], abs(n))[::-1], base.delay * n)  # fmt: skip
        if tag == "call" and node[1] == "exp" and len(node[2]) == 1:
            argument = walk(node[2][0])
            k = np.trim_zeros(argument.num, "f")
            if argument.delay or np.trim_zeros(argument.den, "f").size != 1 or k.size != 2 or k[1] != 0:
                fail(node[3], "exp() is read only as a delay exp(-s*T)", "write exp(-s*T) with T a delay in seconds")
            delay = -k[0] / argument.den[-1]
            if not delay > 0:
                fail(node[3], f"exp({-delay:g} s) is not a delay: T must be positive")
            return _Rational([1.0], [1.0], float(delay))
        if tag == "call":
            fail(node[3], f"{node[1]}() is not a rational function of s", "H(s) is a ratio of polynomials in s")
        offset = node[-1] if isinstance(node[-1], int) else 0
        fail(offset, "H(s) must be a ratio of polynomials in s (+ - * / and whole powers)")

    h = walk(expression.tree)
    num, den = np.trim_zeros(h.num, "f"), np.trim_zeros(h.den, "f")
    if den.size == 0:
        fail(0, "the denominator is zero")
    if num.size == 0:
        num = np.zeros(1)
    if not (np.all(np.isfinite(num)) and np.all(np.isfinite(den))):
        fail(0, "H(s) has coefficients that are not finite")
    if num.size > den.size:
        fail(0, f"H(s) is improper: its numerator has degree {num.size - 1} and its denominator {den.size - 1}",
             "a LAPLACE source needs at least as many poles as zeros (add a far pole: /(1+s/1e9))")  # fmt: skip
    return tuple((num / den[0]).tolist()), tuple((den / den[0]).tolist()), h.delay


def expand_laplace(source: _Laplace) -> list[Element]:
    """The primitive elements of a LAPLACE source (see the module docstring)."""
    import numpy as np

    name, span = source.name, source.span
    num, den, delay = (np.asarray(source.transfer[0]), np.asarray(source.transfer[1]), source.transfer[2])
    order = den.size - 1
    roots = np.roots(den) if order else np.zeros(0)
    scales = np.abs(roots[roots != 0])
    tau = float(np.exp(-np.mean(np.log(scales)))) if scales.size else 1.0
    # H in x = s tau: coefficients of the monic denominator and the numerator, ascending powers of x
    powers = tau ** np.arange(order + 1)
    a = den[::-1] / powers
    a = a / a[-1]
    b = np.concatenate([num[::-1], np.zeros(order + 1 - num.size)]) / powers * (tau**order)
    d = b[order] if order else b[0]
    c = b[:order] - d * a[:order]
    parts: list[Element] = []
    u_pos, u_neg = source.nc_pos, source.nc_neg
    states = [f"{name}.x{k}" for k in range(1, order + 1)]
    for k, node in enumerate(states):
        parts.append(Capacitor(node, node, "0", tau, span=span))
        if k + 1 < order:  # tau x_k' = x_{k+1}
            parts.append(VCCS(f"{node}.G", "0", node, states[k + 1], "0", 1.0, span=span))
        else:  # tau x_n' = -sum a_j x_{j+1} + u
            parts += [VCCS(f"{node}.G{j + 1}", "0", node, states[j], "0", -float(a[j]), span=span)
                      for j in range(order) if a[j] != 0]  # fmt: skip
            parts.append(VCCS(f"{node}.Gu", "0", node, u_pos, u_neg, 1.0, span=span))
    y = f"{name}.y"
    parts.append(Resistor(f"{y}.R", y, "0", 1.0, span=span))
    parts += [VCCS(f"{y}.G{j + 1}", "0", y, states[j], "0", float(c[j]), span=span) for j in range(order) if c[j]]
    if d:
        parts.append(VCCS(f"{y}.Gu", "0", y, u_pos, u_neg, float(d), span=span))
    out, gain = y, 1.0
    if delay:
        parts += _delay_line(name, y, delay, span)
        out, gain = f"{name}.T.out", 2.0  # the matched line halves the wave
    if isinstance(source, LaplaceVoltage):
        parts.append(VCVS(name, source.n_pos, source.n_neg, out, "0", gain, span=span))
    else:
        parts.append(VCCS(name, source.n_pos, source.n_neg, out, "0", gain, span=span))
    return parts


def _delay_line(name: str, node: str, delay: float, span: Span | None) -> list[Element]:
    """A matched 1-ohm line of ``delay`` from a follower of ``node`` to ``NAME.T.out`` (half the delayed voltage)."""
    into, out = f"{name}.T.in", f"{name}.T.out"
    return [
        VCVS(f"{name}.T.E", f"{name}.T.s", "0", node, "0", 1.0, span=span),
        Resistor(f"{name}.T.Rs", f"{name}.T.s", into, 1.0, span=span),
        TransmissionLine(f"{name}.T", into, "0", out, "0", 1.0, delay, span=span),
        Resistor(f"{name}.T.Rl", out, "0", 1.0, span=span),
    ]
