"""Discrete-time models as text: H(z), its difference equation, and the sampled matrices."""

from __future__ import annotations

import numpy as np

from .model import matrix_text
from .terms import number, polynomial, signed_sum

__all__ = ["difference_equation", "discrete_transfer_text", "discrete_model_text"]


def difference_equation(num, den, *, output: str = "y", input: str = "u") -> str:
    """``y[k] = -a1 y[k-1] - ... + b0 u[k] + b1 u[k-1] + ...`` for G(z) = num(z)/den(z).

    Parameters
    ----------
    num, den : coefficients in descending powers of z (den[0] != 0)
    output, input : the names written for y and u

    Examples
    --------
    The lecture notes' phase-lead controller by forward Euler (seed 002, section 2.5):

    >>> print(difference_equation([10, -5], [1, -0.9], output="u", input="e"))
    u[k] = 0.9 u[k-1] + 10 e[k] - 5 e[k-1]
    """
    num = np.atleast_1d(np.asarray(num, dtype=float))
    den = np.atleast_1d(np.asarray(den, dtype=float))
    order = max(den.size, num.size) - 1
    a = np.concatenate([den, np.zeros(order + 1 - den.size)]) / den[0]
    b = np.concatenate([np.zeros(order + 1 - num.size), num]) / den[0]
    signal = lambda name, delay: f"{name}[k]" if delay == 0 else f"{name}[k-{delay}]"  # noqa: E731
    terms = [(-a[i], signal(output, i)) for i in range(1, order + 1)]
    terms += [(b[i], signal(input, i)) for i in range(order + 1)]
    return f"{output}[k] = {signed_sum(terms)}"


def _z_polynomial(coefficients) -> str:
    text = polynomial(coefficients, "z")
    return text if text == "0" else f"({text})"


def discrete_transfer_text(function, numd, dend, ts: float, method: str) -> str:
    """What ``netc discretize --input`` prints: H(z) with its sample time and method, then its difference equation."""
    return (
        f"H(z) = {_z_polynomial(numd)} / {_z_polynomial(dend)}    (T = {number(ts)} s, {method})\n"
        + difference_equation(numd, dend, output=function.output, input=function.input)
        + "\n"
    )


def discrete_model_text(model) -> str:
    """What ``netc discretize`` prints for a model: its equations, sample time and method, then Ad, Bd, Cd, Dd."""
    return (
        f"x[k+1] = Ad x[k] + Bd u[k],  y[k] = Cd x[k] + Dd u[k]    (T = {number(model.ts)} s, {model.method})\n"
        + matrix_text("Ad", model.Ad, model.states, model.states)
        + matrix_text("Bd", model.Bd, model.states, model.inputs)
        + matrix_text("Cd", model.Cd, model.outputs, model.states)
        + matrix_text("Dd", model.Dd, model.outputs, model.inputs)
    )
