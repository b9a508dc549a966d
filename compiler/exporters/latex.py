r"""The ``latex`` export: state equations and matrices, and transfer functions, ready for a report.

Output is display math, ``$$ ... $$`` around an ``aligned`` block (amsmath;
Jupyter renders it through ``_repr_latex_``). Matrices are ``bmatrix`` up to
ten columns (amsmath's default limit) and ``\left[\begin{array}...`` beyond;
past ``SHOWN_STATES`` rows or columns (``netc.compiler.report.model``) a
matrix shows its first three and last entries with dots and its size as a
subscript, and the name vectors likewise, so a large model stays readable
(and small). Numbers follow the reports' precision rule, ten significant
digits (``netc.compiler.report.terms``): ``50000000`` where the model holds
``50000000.00000017``, ``10^{-6}`` for ``1e-06``. Names are
typeset: states ``v_C1`` -> ``v_{C1}``, ``i_X1.L1`` -> ``i_{X1.L1}``; signals
``v(out)`` -> ``v(\mathrm{out})``, ``v(a,b)`` -> ``v(\mathrm{a},\mathrm{b})``;
inputs ``V1`` -> ``\mathrm{V1}``; TeX's special characters escaped.
"""

from __future__ import annotations

import re

from netc.compiler.report.model import SHOWN_STATES
from netc.compiler.report.terms import LATEX, factor_list, factors, lone_factor, polynomial

from .numbers import dense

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


def _shown(size: int) -> list[int | None]:
    """The positions written along a dimension: all of them, or past ``SHOWN_STATES`` the first three, a gap (None), the last."""
    return list(range(size)) if size <= SHOWN_STATES else [0, 1, 2, None, size - 1]


def _matrix(matrix) -> str:
    """A bmatrix (an array past ten columns); a large one as its corners with dots, its size as a subscript."""
    rows, cols = _shown(matrix.shape[0]), _shown(matrix.shape[1])
    known = lambda index: [k for k in index if k is not None]  # noqa: E731
    block = dense(matrix[known(rows)][:, known(cols)])  # only the entries shown: a large A stays sparse
    where_row = {k: i for i, k in enumerate(known(rows))}
    where_col = {k: j for j, k in enumerate(known(cols))}

    def cell(r, c) -> str:
        if r is None:
            return r"\ddots" if c is None else r"\vdots"
        return r"\cdots" if c is None else LATEX.number(block[where_row[r], where_col[c]])

    body = r" \\ ".join(" & ".join(cell(r, c) for c in cols) for r in rows)
    if len(cols) <= _BMATRIX_COLUMNS:
        text = rf"\begin{{bmatrix}} {body} \end{{bmatrix}}"
    else:
        text = rf"\left[\begin{{array}}{{{'r' * len(cols)}}} {body} \end{{array}}\right]"
    if len(rows) < matrix.shape[0] or len(cols) < matrix.shape[1]:
        text += rf"_{{{matrix.shape[0]} \times {matrix.shape[1]}}}"
    return text


def _vector(names) -> str:
    shown = [r"\vdots" if k is None else name_latex(names[k]) for k in _shown(len(names))]
    return r"\begin{bmatrix} " + r" \\ ".join(shown) + r" \end{bmatrix}"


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
    A, B, C, D = model.A, model.B, model.C, model.D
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


def _fraction(numerator: str, denominator: str | None) -> str:
    return numerator if denominator is None else rf"\frac{{{numerator}}}{{{denominator}}}"


def transfer_latex(function) -> str:
    r"""H(s) as LaTeX display math: the ratio it names, a fraction of polynomials, and its factored form.

    ``H(s) = \frac{v(\mathrm{out})}{\mathrm{V1}} = \frac{num}{den} = \frac{k\,(s - z)...}{(s - p)...}``,
    with the coefficients of :attr:`TransferFunction.num` and ``den`` to ten
    significant digits; real roots factor as ``(s + a)``, complex pairs as
    real quadratics. The factored form is left out when it reads the same.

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
    denominator = polynomial(function.den, "s", LATEX) if has_poles else None
    parts.append(_fraction(polynomial(function.num, "s", LATEX), denominator))
    factored = LATEX.number(function.gain)
    if function.zeros.size:
        factored += r"\," + factors(function.zeros, "s", LATEX)
    poles = factor_list(function.poles, "s", LATEX)
    below = poles[0][1:-1] if lone_factor(poles) else LATEX.product.join(poles)
    factored = _fraction(factored, below if has_poles else None)
    if factored != parts[-1]:
        parts.append(factored)
    return _display([f"{symbol} &= " + " = ".join(parts)])
