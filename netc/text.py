"""Plain-text renderings of models and transfer functions, the way a student writes them in a report."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

__all__ = ["number", "matrix_text", "model_text", "descriptor_text", "transfer_text"]

#: models with more states than this show sizes, not matrices
_SHOWN_STATES = 30


def number(x: float) -> str:
    """Up to 10 significant digits, without a trailing exponent when none is needed; -0 reads 0."""
    text = f"{x:.10g}"
    return "0" if text in ("-0", "0") else text


def matrix_text(name: str, matrix, rows, cols) -> str:
    """``name =`` then the matrix with its rows and columns labelled."""
    M = matrix.toarray() if sp.issparse(matrix) else np.asarray(matrix)
    if M.size == 0:
        return f"{name} = [] ({M.shape[0]}x{M.shape[1]})\n"
    cells = [[number(v) for v in row] for row in M]
    width = max([len(c) for row in cells for c in row] + [len(c) for c in cols])
    label = max(len(r) for r in rows)
    lines = [f"{name} ="]
    lines.append(" " * (label + 4) + "  ".join(c.rjust(width) for c in cols))
    for r, row in zip(rows, cells):
        lines.append("  " + r.ljust(label) + "  " + "  ".join(c.rjust(width) for c in row))
    return "\n".join(lines) + "\n"


def _combination(row, names) -> str:
    terms = []
    for value, name in zip(row, names):
        if value == 0:
            continue
        magnitude = "" if abs(value) == 1 else number(abs(value)) + " "
        terms.append(("-" if value < 0 else "+", magnitude + name))
    if not terms:
        return "0"
    text = ("-" if terms[0][0] == "-" else "") + terms[0][1]
    return text + "".join(f" {sign} {term}" for sign, term in terms[1:])


def model_text(model) -> str:
    """What ``netc compile`` prints: states and their meaning, eliminations, equations and matrices."""
    n, m, p = model.shape
    out = [f"{model.title}\n" if model.title else ""]
    out.append(f"states ({n}):\n" + "".join(f"  {d}\n" for d in model.definitions[:_SHOWN_STATES]))
    if n > _SHOWN_STATES:
        out.append(f"  ... and {n - _SHOWN_STATES} more\n")
    out.append(f"inputs ({m}): {', '.join(model.inputs) or 'none'}\n")
    out.append(f"outputs ({p}): {', '.join(model.outputs) or 'none'}\n")
    if model.eliminated:
        out.append("not states:\n" + "".join(f"  {e.element}: {e.reason}\n" for e in model.eliminated))
    out += [f"note: {note}\n" for note in model.notes]
    if n > _SHOWN_STATES:
        A = model.A
        nnz = A.nnz if sp.issparse(A) else int(np.count_nonzero(A))
        out.append(f"\nA is {n}x{n} with {nnz} nonzeros; use --format json, npz or mat for the matrices\n")
        return "".join(out)
    A, B, C, D = model.dense()
    inputs = list(model.inputs)
    out.append("\nstate equations:\n")
    for i, state in enumerate(model.states):
        out.append(f"  d/dt {state} = {_combination(np.r_[A[i], B[i]], list(model.states) + inputs)}\n")
    out.append("output equations:\n")
    for i, signal in enumerate(model.outputs):
        out.append(f"  {signal} = {_combination(np.r_[C[i], D[i]], list(model.states) + inputs)}\n")
    out.append("\n")
    for name, M, rows, cols in (
        ("A", A, model.states, model.states),
        ("B", B, model.states, inputs),
        ("C", C, model.outputs, model.states),
        ("D", D, model.outputs, inputs),
    ):
        out.append(matrix_text(name, M, rows, cols) if M.size else f"{name} = [] ({M.shape[0]}x{M.shape[1]})\n")
    out.append("x0 = [" + ", ".join(number(v) for v in model.x0) + "]\n")
    return "".join(out)


def descriptor_text(descriptor) -> str:
    """A summary of the sparse MNA descriptor."""
    lines = [f"{descriptor.title}" if descriptor.title else "", "E x' = A x + B u,  y = C x + F x' + D u"]
    lines.append(
        f"unknowns ({descriptor.size}): "
        + ", ".join(descriptor.unknowns[:20])
        + (" ..." if descriptor.size > 20 else "")
    )
    lines.append(f"inputs ({len(descriptor.inputs)}): " + ", ".join(descriptor.inputs))
    lines.append(f"outputs ({len(descriptor.outputs)}): " + ", ".join(descriptor.outputs))
    for name in "EABCFD":
        M = getattr(descriptor, name)
        lines.append(f"{name}: {M.shape[0]}x{M.shape[1]}, {M.nnz} nonzeros")
    return "\n".join(lines).lstrip("\n") + "\n"


def transfer_text(tf) -> str:
    """H(s) as a fraction and in factored form, then what the course asks next."""
    from netc.compiler.lti.transfer import group_roots

    lines = [tf.text()]
    dc = tf.dc_gain
    lines.append(f"  DC gain H(0) = {number(dc)}" if dc is not None else "  DC gain: none (a pole at s = 0)")
    for label, roots in (("zeros", tf.zeros), ("poles", tf.poles)):
        groups = group_roots(roots)
        shown = ", ".join(
            (
                f"{number(r.real)}"
                if r.imag == 0
                else f"{number(r.real)} {'+' if r.imag > 0 else '-'} {number(abs(r.imag))}j"
            )
            + (f" (x{k})" if k > 1 else "")
            for r, k in groups
        )
        lines.append(f"  {label}: {shown or 'none'}")
    modes = tf.natural_modes()
    lines.append(f"  natural modes: {', '.join(modes) if modes else 'none'}")
    stability = tf.stability()
    lines.append(
        f"  stability: {stability['asymptotic']} (asymptotic); BIBO {'stable' if stability['bibo'] else 'unstable'}"
    )
    if not tf.is_proper:
        lines.append("  improper: more zeros than poles, so not BIBO stable")
    order = tf.second_order()
    if order and "time_constant" in order:
        lines.append(f"  first order: tau = {number(order['time_constant'])} s")
    elif order:
        lines.append(
            f"  second order: wn = {number(order['natural_frequency'])} rad/s, zeta = {number(order['damping_ratio'])}"
        )
    return "\n".join(lines) + "\n"
