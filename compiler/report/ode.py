"""The input-output differential equation as the lecture notes write it, with its initial values and cancellations."""

from __future__ import annotations

import numpy as np

from .kalman import hidden_mode_text
from .terms import factor, number, polynomial, signed_sum

__all__ = ["ode_text"]


def _derivative(name: str, k: int) -> str:
    """``y``, ``y'``, ``y''``, ``y'''``, ``y^(4)``."""
    return name if k == 0 else name + ("'" * k if k <= 3 else f"^({k})")


def _derivatives(coefficients: np.ndarray, name: str) -> str:
    """``y'' + 3 y' + 2 y``: a polynomial in D applied to ``name``, term by term."""
    degree = coefficients.size - 1
    return signed_sum((c, _derivative(name, degree - i)) for i, c in enumerate(coefficients))


def _applied(coefficients: np.ndarray, name: str) -> str:
    """``(D^2 + 3 D + 2) y``, ``2 x``, ``0.5 D x``: Q(D) or P(D) in front of a signal."""
    text = polynomial(coefficients, "D")
    if text == "0":
        return "0"
    if text in ("1", "-1"):
        return text[:-1] + name
    return f"({text}) {name}" if np.count_nonzero(coefficients) > 1 else f"{text} {name}"


def ode_text(equation) -> str:
    """What ``netc ode`` prints: the legend, Q(D) y = P(D) x both ways, y's values at 0-, what cancelled.

    Examples
    --------
    >>> from netc.compiler.lti.ode import differential_equation
    >>> print(ode_text(differential_equation([[0, 1], [-1, -2]], [0, 1], [0, -2], [1], [1, 0])), end="")
    y = y, x = x, D = d/dt
      (D^2 + 2 D + 1) y = (D^2 + 1) x
      y'' + 2 y' + y = x'' + x
    initial values (x = 0 for t < 0; the state at 0- from IC=): y(0-) = 0, y'(0-) = 2
    order 2 = the model's 2 states: nothing cancels
    """
    e = equation
    lines = [e.title] if e.title else []
    lines.append(f"y = {e.output}" + (f", x = {e.input}" if e.input else " (no input)") + ", D = d/dt")
    lines += [f"note: {note}" for note in e.notes]
    lines.append(f"  {_applied(e.q, 'y')} = {_applied(e.p, 'x') if e.input else '0'}")
    lines.append(f"  {_derivatives(e.q, 'y')} = {_derivatives(e.p, 'x') if e.input else '0'}")
    if e.degree:
        values = ", ".join(f"{_derivative('y', k)}(0-) = {number(v)}" for k, v in enumerate(e.y0))
        source = "x = 0 for t < 0; " if e.input else ""
        lines.append(f"initial values ({source}the state at 0- from IC=): {values}")
    if e.improper:
        lines.append(
            "improper: y needs derivatives of x (P has a higher degree than Q); (A, B, C, D) cannot express it"
        )
    if e.degree < e.order:
        removed = ", ".join(hidden_mode_text(m) for m in e.cancelled) or "none"
        lines.append(f"order {e.degree} < {e.order} states: cancelled {removed}")
        lines.append(f"  before cancelling: {_applied(e.full_q, 'y')} = {_applied(e.full_p, 'x') if e.input else '0'}")
    else:
        plural = "s" if e.order != 1 else ""
        lines.append(
            f"order {e.degree} = the model's {e.order} state{plural}" + ("" if e.shared else ": nothing cancels")
        )
    for root, k in e.shared:
        lines.append(
            f"kept: {factor(root, k, 'D')} divides both P and Q, and H(s) = P/Q cancels it (the input cannot "
            "excite that mode); the initial state does and y shows it, so with these initial values the "
            "equation needs it"
        )
    return "\n".join(lines) + "\n"
