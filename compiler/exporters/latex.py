r"""The ``latex`` export: state equations and matrices, and transfer functions, ready for a report.

Output is display math, ``$$ ... $$`` around an ``aligned`` block (amsmath;
Jupyter renders it through ``_repr_latex_``). Matrices are ``bmatrix`` up to
ten columns (amsmath's default limit) and ``\left[\begin{array}...`` beyond.
Numbers are written exactly (``netc.compiler.exporters.numbers.exact``). Names are
typeset: states ``v_C1`` -> ``v_{C1}``, ``i_X1.L1`` -> ``i_{X1.L1}``; signals
``v(out)`` -> ``v(\mathrm{out})``, ``v(a,b)`` -> ``v(\mathrm{a},\mathrm{b})``;
inputs ``V1`` -> ``\mathrm{V1}``; TeX's special characters escaped.
"""

from __future__ import annotations

import re

import numpy as np

from netc.compiler.lti.transfer import group_roots

from .numbers import dense, exact

__all__ = ["model_latex", "transfer_latex", "name_latex"]

_STATE = re.compile(r"^([vi])_(.+)$")
_SIGNAL = re.compile(r"^([vViI])\((.+)\)$")
_SPECIAL = {
    "\\": r"\backslash{}",
    "_": r"\_",
    "#": r"\#",
    "%": r"\%",
    "&": r"\&",
    "$": r"\$",
    "{": r"\{",
    "}": r"\}",
    "~": r"\sim{}",
    "^": r"\wedge{}",
}
_BMATRIX_COLUMNS = 10


def _escape(text: str) -> str:
    return "".join(_SPECIAL.get(ch, ch) for ch in text)


def name_latex(name: str) -> str:
    r"""A netc name typeset for math mode: ``v_C1`` -> ``v_{C1}``, ``v(a,b)`` -> ``v(\mathrm{a},\mathrm{b})``."""
    state = _STATE.match(name)
    if state:
        return f"{state[1]}_{{{_escape(state[2])}}}"
    signal = _SIGNAL.match(name)
    if signal:
        parts = ",".join(rf"\mathrm{{{_escape(p)}}}" for p in signal[2].split(","))
        return f"{signal[1]}({parts})"
    return rf"\mathrm{{{_escape(name)}}}"


def _matrix(matrix: np.ndarray) -> str:
    rows = [" & ".join(exact(v) for v in row) for row in matrix]
    body = r" \\ ".join(rows)
    if matrix.shape[1] <= _BMATRIX_COLUMNS:
        return rf"\begin{{bmatrix}} {body} \end{{bmatrix}}"
    return rf"\left[\begin{{array}}{{{'r' * matrix.shape[1]}}} {body} \end{{array}}\right]"


def _vector(names) -> str:
    return r"\begin{bmatrix} " + r" \\ ".join(name_latex(n) for n in names) + r" \end{bmatrix}"


def _display(lines: list[str]) -> str:
    return "$$\n\\begin{aligned}\n" + " \\\\\n".join(lines) + "\n\\end{aligned}\n$$\n"


def _line(pairs: list[tuple[str, str]]) -> str:
    r"""``lhs &= rhs,\quad lhs = rhs ...``: one line of the aligned block, aligned at its first ``=``."""
    (lhs, rhs), *rest = pairs
    return f"{lhs} &= {rhs}" + "".join(rf",\quad {left} = {right}" for left, right in rest)


def model_latex(model) -> str:
    r"""The model's state equations, its named vectors and its matrices as LaTeX display math.

    Lines: :math:`\dot{\mathbf{x}} = A\mathbf{x} + B\mathbf{u}` and
    :math:`\mathbf{y} = C\mathbf{x} + D\mathbf{u}`; the vectors x, u and y
    with the state, input and output names; A and B; C and D. Terms of an
    empty dimension (no states, inputs or outputs) are left out.

    Parameters
    ----------
    model : compiler.StateSpace

    Returns
    -------
    str
        ``$$\begin{aligned} ... \end{aligned}$$``, for a LaTeX document with amsmath or for Jupyter.

    Examples
    --------
    >>> import netc
    >>> model = netc.compile(netc.parse("rc\nV1 1 0 AC 1\nR1 1 2 1k\nC1 2 0 1u\n.print ac v(2)\n"))
    >>> print(model_latex(model).splitlines()[2])
    \dot{\mathbf{x}} &= A\,\mathbf{x} + B\,\mathbf{u} \\
    >>> print(model_latex(model).splitlines()[4].split(",")[0])
    \mathbf{x} &= \begin{bmatrix} v_{C1} \end{bmatrix}
    """
    n, m, p = model.shape
    A, B, C, D = (dense(getattr(model, name)) for name in "ABCD")
    x, u, y = r"\mathbf{x}", r"\mathbf{u}", r"\mathbf{y}"
    equations, vectors, first, second = [], [], [], []
    if n:
        equations.append([(rf"\dot{{{x}}}", rf"A\,{x}" + (rf" + B\,{u}" if m else ""))])
        vectors.append((x, _vector(model.states)))
        first.append(("A", _matrix(A)))
    if m:
        vectors.append((u, _vector(model.inputs)))
        if n:
            first.append(("B", _matrix(B)))
    if p:
        terms = ([rf"C\,{x}"] if n else []) + ([rf"D\,{u}"] if m else [])
        equations.append([(y, " + ".join(terms) or r"\mathbf{0}")])
        vectors.append((y, _vector(model.outputs)))
        second += ([("C", _matrix(C))] if n else []) + ([("D", _matrix(D))] if m else [])
    groups = [*equations, vectors, first, second]
    return _display([_line(group) for group in groups if group])


def _polynomial(coefficients) -> str:
    """Descending coefficients as ``c_0\\,s^{k} + ... + c_k``; a unit coefficient of a power of s is left out."""
    degree = len(coefficients) - 1
    terms = []
    for k, c in enumerate(coefficients):
        power = degree - k
        if c == 0:
            continue
        variable = "" if power == 0 else ("s" if power == 1 else f"s^{{{power}}}")
        body = exact(abs(c))
        if variable:
            body = variable if abs(c) == 1 else rf"{body}\,{variable}"
        terms.append(("-" if c < 0 else "+", body))
    if not terms:
        return "0"
    text = ("-" if terms[0][0] == "-" else "") + terms[0][1]
    return text + "".join(f" {sign} {body}" for sign, body in terms[1:])


def _factors(roots, *, bare: bool = False) -> str:
    """``(s + a)`` per real root, ``(s^{2} + b\\,s + c)`` per complex pair, powers for multiplicities.

    With ``bare``, a lone factor loses its parentheses (a denominator needs none).
    """
    parts = []
    for root, multiplicity in group_roots(roots):
        if root.imag < 0:
            continue
        if root.imag == 0:
            factor = "s" if root.real == 0 else f"({_polynomial([1.0, -root.real])})"
        else:
            factor = f"({_polynomial([1.0, -2.0 * root.real, root.real**2 + root.imag**2])})"
        parts.append(factor + (f"^{{{multiplicity}}}" if multiplicity > 1 else ""))
    if bare and len(parts) == 1 and parts[0].startswith("(") and parts[0].endswith(")"):
        return parts[0][1:-1]
    return r"\,".join(parts)


def _fraction(numerator: str, denominator: str | None) -> str:
    return numerator if denominator is None else rf"\frac{{{numerator}}}{{{denominator}}}"


def transfer_latex(function) -> str:
    r"""H(s) as LaTeX display math: the ratio it names, a fraction of polynomials, and its factored form.

    ``H(s) = \frac{v(\mathrm{out})}{\mathrm{V1}} = \frac{num}{den} = \frac{k\,(s - z)...}{(s - p)...}``,
    with the coefficients of :attr:`TransferFunction.num` and ``den`` written
    exactly; real roots factor as ``(s + a)``, complex pairs as real
    quadratics. The factored form is left out when it reads the same.

    Parameters
    ----------
    function : compiler.TransferFunction

    Returns
    -------
    str
        ``$$\begin{aligned} ... \end{aligned}$$``.
    """
    symbol = f"{function.symbol}(s)"
    parts = []
    if function.input and function.output:
        parts.append(_fraction(name_latex(function.output), name_latex(function.input)))
    has_poles = bool(function.poles.size)
    parts.append(_fraction(_polynomial(function.num), _polynomial(function.den) if has_poles else None))
    factored = exact(function.gain)
    if function.zeros.size:
        factored += r"\," + _factors(function.zeros)
    factored = _fraction(factored, _factors(function.poles, bare=True) if has_poles else None)
    if factored != parts[-1]:
        parts.append(factored)
    return _display([f"{symbol} &= " + " = ".join(parts)])
