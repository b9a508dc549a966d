"""Closed-form time responses: sums of exponentials and damped sinusoids, from partial fractions of Y(s).

Y(s) is H(s)/s for a step, H(s) for an impulse, C (sI - A)^-1 x~0 for the
zero-input response and the sum of H_j(s) u_j / s over the deck's DC sources
for the zero-state one (the total is both: the ``uic`` transient, from
x~0 = x0 - input_shift u). Its denominator is factored over the symbols (or
over the rationals, for numeric coefficients); a factor (a s + b)^k gives
t^(k-1) e^(-b t / a), a quadratic a s^2 + b s + c gives e^(-alpha t) times a
cosine and a sine of omega t, or two exponentials, as the circuit's own
values make its roots complex or real. A denominator that does not factor
so is inverted with numeric coefficients instead, and a note says so. The
polynomial part of an improper Y gives DiracDelta terms. Every response is
checked against the numeric model's matrix exponential at a few times.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
import sympy

from netc.compiler.compilation import compile_model
from netc.netlist.circuit import Circuit
from netc.netlist.diagnostics import CircuitError

from .check import agree, element_values
from .laplace import s, t
from .model import symbolic_model
from .printing import expression_text
from .transfer import symbolic_transfer_functions

__all__ = ["ClosedForm", "closed_form", "inverse_laplace", "KINDS"]

KINDS = ("step", "impulse", "zero_input", "zero_state", "total")


@dataclass(frozen=True)
class ClosedForm:
    """The response of each output as an expression in t (t >= 0), and how it was obtained."""

    kind: str
    responses: dict[str, sympy.Expr]
    symbols: tuple[str, ...]
    notes: tuple[str, ...] = ()

    def to_json(self) -> dict[str, str]:
        """``{SIG: SymPy-parsable expression in t}``."""
        return {signal: expression_text(expr) for signal, expr in self.responses.items()}


class _NotFactored(ArithmeticError):
    """The denominator has a factor of degree above two in s (over the symbols)."""


def _quadratic(c1, c0, a, b, e, values):
    """The inverse of (c1 s + c0) / (a s^2 + b s + e), its roots complex or real as the circuit's values say."""
    alpha = b / (2 * a)
    square = sympy.cancel(e / a - alpha**2)
    at = complex(sympy.N(square.xreplace(values)))
    if abs(at.real) <= 1e-12 * abs(complex(sympy.N((e / a).xreplace(values)))):
        raise _NotFactored("critically damped at the circuit's values")
    if at.real > 0:
        w = sympy.sqrt(square)
        return sympy.exp(-alpha * t) * (c1 / a * sympy.cos(w * t) + (c0 - c1 * alpha) / (a * w) * sympy.sin(w * t))
    beta = sympy.sqrt(-square)
    r1, r2 = -alpha + beta, -alpha - beta
    return sum((c1 * r + c0) / (a * (r - other)) * sympy.exp(r * t) for r, other in ((r1, r2), (r2, r1)))


def _inverse_term(term, values):
    numerator, denominator = sympy.fraction(sympy.factor_terms(term))
    factors = sympy.factor_list(denominator, s)
    constant, parts = factors
    nonconstant = [(f, k) for f, k in parts if f.has(s)]
    if not nonconstant:
        return None
    if len(nonconstant) > 1:
        raise _NotFactored("partial fractions left a term with two factors")
    ((base, power),) = nonconstant
    scale = constant * sympy.Mul(*(f**k for f, k in parts if not f.has(s)))
    top = sympy.Poly(numerator, s)
    poly = sympy.Poly(base, s)
    if poly.degree() == 1:
        a, b = poly.all_coeffs()
        if top.degree() > 0:
            raise _NotFactored("a numerator of degree one over a linear factor")
        c = top.as_expr() / scale
        return c / a**power * t ** (power - 1) / sympy.factorial(power - 1) * sympy.exp(-b / a * t)
    if poly.degree() == 2 and power == 1:
        a, b, e = poly.all_coeffs()
        coefficients = top.all_coeffs()
        c1, c0 = ([0] * (2 - len(coefficients)) + coefficients)[-2:]
        return _quadratic(c1 / scale, c0 / scale, a, b, e, values)
    raise _NotFactored(f"a factor of degree {poly.degree()} (power {power}) in s")


def inverse_laplace(Y: sympy.Expr, values: dict) -> sympy.Expr:
    """y(t), t >= 0, of a rational Y(s) whose denominator factors into first- and second-order factors.

    ``values`` (symbol -> number) decide whether a quadratic factor's roots are real or complex.

    Raises
    ------
    _NotFactored
        When the denominator has a factor of higher degree, or a quadratic is critically damped.
    """
    Y = sympy.cancel(sympy.together(Y), s)
    numerator, denominator = sympy.fraction(Y)
    N, D = sympy.Poly(numerator, s), sympy.Poly(denominator, s)
    quotient, remainder = sympy.div(N, D)
    result = sympy.S.Zero
    for k, c in enumerate(reversed(quotient.all_coeffs())):
        if c != 0:
            result += c * (sympy.DiracDelta(t) if k == 0 else sympy.DiracDelta(t, k))
    if remainder.is_zero:
        return result
    for term in sympy.Add.make_args(sympy.apart(remainder.as_expr() / D.as_expr(), s)):
        inverse = _inverse_term(term, values)
        if inverse is not None:
            result += inverse
    return result


def _laplace(circuit, outputs, kind, source, symbols):
    """(signal -> Y(s), symbol names, the numeric model)."""
    model = compile_model(circuit, outputs)
    if kind in ("step", "impulse"):
        if source is None:
            if len(model.inputs) != 1:
                raise CircuitError.at(
                    None, f"a {kind} response needs its source", f"name one of {', '.join(model.inputs)}"
                )
            source = model.inputs[0]
        functions = symbolic_transfer_functions(circuit, inputs=[source], outputs=outputs, symbols=symbols)
        return {h.output: h.expr / s if kind == "step" else h.expr for h in functions}, functions, model
    responses = {signal: sympy.S.Zero for signal in model.outputs}
    names: list = []
    if kind in ("zero_state", "total"):
        for src in model.sources:
            if src.waveform is not None:
                raise CircuitError.at(
                    src.span,
                    f"{src.name} has a {type(src.waveform).__name__} waveform: the closed form covers DC sources "
                    "switched on at t = 0",
                    "ask for the step or impulse response of one source instead (--step SRC --closed-form)",
                )
        active = [src for src in model.sources if src.dc != 0]
        if active:
            functions = symbolic_transfer_functions(
                circuit, inputs=[src.name for src in active], outputs=outputs, symbols=symbols
            )
            names += functions
            amplitudes = {src.name: sympy.Rational(repr(float(src.dc))) for src in active}
            for h in functions:
                responses[h.output] += h.expr * amplitudes[h.input] / s
    if kind in ("zero_input", "total"):
        symbolic = symbolic_model(circuit, outputs, symbols=symbols)
        names.append(symbolic)
        x0 = np.asarray(model.x0, dtype=float)
        if kind == "total" and model.input_shift is not None:
            x0 = x0 - np.asarray(model.input_shift) @ np.array([src.dc for src in model.sources])
        n = len(model.states)
        if n and np.any(x0):
            A = sympy.Matrix([[v.expr for v in row] for row in symbolic.A])
            C = sympy.Matrix([[v.expr for v in row] for row in symbolic.C])
            x = sympy.Matrix([sympy.Rational(repr(float(v))) for v in x0])
            free = (s * sympy.eye(n) - A).LUsolve(x)
            for i, signal in enumerate(model.outputs):
                responses[signal] += sympy.cancel((C[i, :] * free)[0])
    return responses, names, model


def closed_form(
    circuit: Circuit,
    outputs: Sequence[str] | None = None,
    *,
    kind: str = "total",
    source: str | None = None,
    symbols: Sequence[str] | None = (),
) -> ClosedForm:
    """The closed-form response of each output (see the module docstring and `KINDS`).

    ``symbols=()`` keeps every value a number; None or names keep values symbolic
    where the denominator factors into first- and second-order factors over them.

    Raises
    ------
    CircuitError
        For an unknown kind, a waveform source, or a response that disagrees with the numeric model.
    """
    if kind not in KINDS:
        raise CircuitError.at(None, f"unknown response {kind!r}", f"choose one of {', '.join(KINDS)}")
    transforms, parts, model = _laplace(circuit, outputs, kind, source, symbols)
    from .symbols import symbol_table

    values = {
        k.sympy(): sympy.Rational(v.numerator, v.denominator)
        for k, v in element_values(symbol_table(circuit, symbols), circuit).items()
    }
    notes = []
    responses = {}
    for signal, Y in transforms.items():
        try:
            responses[signal] = inverse_laplace(Y, values)
        except _NotFactored as exc:
            numeric = Y.xreplace(values)
            try:
                responses[signal] = inverse_laplace(numeric, {})
                notes.append(f"{signal}: no partial fractions in the symbols ({exc}); numeric coefficients instead")
            except _NotFactored:
                responses[signal] = _numeric_inverse(numeric)
                notes.append(f"{signal}: Y(s) has no first- and second-order factors ({exc}); poles to 30 digits")
    used = sorted({x.name for expr in responses.values() for x in expr.free_symbols} - {"t"})
    result = ClosedForm(kind, responses, tuple(used), tuple(notes))
    _check(result, model, kind, source, values)
    return result


def _numeric_inverse(Y):
    """y(t) of a rational Y(s) with numeric coefficients: residues at its (simple) poles, found to 30 digits."""
    Y = sympy.cancel(sympy.together(Y), s)
    numerator, denominator = (sympy.Poly(p, s) for p in sympy.fraction(Y))
    quotient, remainder = sympy.div(numerator, denominator)
    result = sum(
        (
            c * (sympy.DiracDelta(t) if k == 0 else sympy.DiracDelta(t, k))
            for k, c in enumerate(reversed(quotient.all_coeffs()))
            if c
        ),
        sympy.S.Zero,
    )
    derivative = denominator.diff(s)
    for root in sympy.Poly(denominator, s).nroots(n=30):
        residue = remainder.eval(root) / derivative.eval(root)
        result += residue * sympy.exp(root * t)
    return sympy.re(sympy.expand_complex(result)) if result.has(sympy.I) else result


def _check(result: ClosedForm, model, kind: str, source, values) -> None:
    """The regular part of each response against the model's matrix exponential at a few times."""
    A, B, C, D = model.dense()
    n = A.shape[0]
    rates = np.abs(la.eigvals(A)) if n else np.zeros(0)
    rates = rates[rates > 0]
    horizon = 3.0 / float(rates.min()) if rates.size else 1.0
    times = horizon * np.array([0.05, 0.3, 1.0])
    u = np.array([src.dc for src in model.sources], dtype=float)
    if kind in ("step", "impulse"):
        column = model.inputs.index(source or model.inputs[0])
        b, x0, u = B[:, column], np.zeros(n), np.eye(len(model.inputs))[column]
    else:
        b = B @ u if kind != "zero_input" else np.zeros(n)
        x0 = np.asarray(model.x0, float) if kind != "zero_state" else np.zeros(n)
        if kind == "total" and model.input_shift is not None:
            x0 = x0 - np.asarray(model.input_shift) @ u
        if kind == "zero_input":
            u = np.zeros_like(u)
    for k, signal in enumerate(model.outputs):
        expr = result.responses[signal].replace(sympy.DiracDelta, lambda *args: 0).xreplace(values)
        f = sympy.lambdify(t, expr, "mpmath")
        for time in times:
            augmented = np.zeros((n + 1, n + 1))
            augmented[:n, :n], augmented[:n, n] = A, b
            state = la.expm(augmented * time) @ np.append(x0, 1.0)
            if kind == "impulse":
                expected = C[k] @ la.expm(A * time) @ b
            else:
                expected = C[k] @ state[:n] + (D[k] @ u if kind != "zero_input" else 0.0)
            got = complex(f(time))
            if not agree(got.real, expected, scale=1e-6 * max(1.0, abs(expected))):
                raise CircuitError.at(
                    None,
                    f"the closed-form {kind} response of {signal} disagrees with the numeric model at t = {time:.6g} s: "
                    f"{got.real:.10g} against {expected:.10g}; the closed form is withheld",
                    "this is a bug in netc's symbolic path; please report it",
                )
