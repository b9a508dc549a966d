"""State-space models and MNA descriptors as text: what each state is, the state equations, labelled matrices."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .terms import number, signed_sum

__all__ = ["SHOWN_STATES", "matrix_text", "model_text", "descriptor_text"]

#: models with more states than this show their sizes, not every entry (in text and in LaTeX)
SHOWN_STATES = 30


def matrix_text(name: str, matrix, rows, cols) -> str:
    """``name =`` then the matrix with its rows and columns labelled.

    >>> print(matrix_text("A", [[0, 2], [-1, -3]], ["v_C1", "i_L1"], ["v_C1", "i_L1"]), end="")
    A =
            v_C1  i_L1
      v_C1     0     2
      i_L1    -1    -3
    """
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


def model_text(model) -> str:
    """What ``netc compile`` prints: states and their meaning, eliminations, equations and matrices.

    Past ``SHOWN_STATES`` states only the sizes are written.
    """
    n, m, p = model.shape
    out = [f"{model.title}\n" if model.title else ""]
    out.append(f"states ({n}):\n" + "".join(f"  {d}\n" for d in model.definitions[:SHOWN_STATES]))
    if n > SHOWN_STATES:
        out.append(f"  ... and {n - SHOWN_STATES} more\n")
    out.append(f"inputs ({m}): {', '.join(model.inputs) or 'none'}\n")
    out.append(f"outputs ({p}): {', '.join(model.outputs) or 'none'}\n")
    if model.eliminated:
        out.append("not states:\n" + "".join(f"  {e.element}: {e.reason}\n" for e in model.eliminated))
    out += [f"note: {note}\n" for note in model.notes]
    if n > SHOWN_STATES:
        A = model.A
        nnz = A.nnz if sp.issparse(A) else int(np.count_nonzero(A))
        out.append(f"\nA is {n}x{n} with {nnz} nonzeros; use --format json, npz or mat for the matrices\n")
        return "".join(out)
    A, B, C, D = model.dense()
    names = list(model.states) + list(model.inputs)
    out.append("\nstate equations:\n")
    for i, state in enumerate(model.states):
        out.append(f"  d/dt {state} = {signed_sum(zip(np.r_[A[i], B[i]], names))}\n")
    out.append("output equations:\n")
    for i, signal in enumerate(model.outputs):
        out.append(f"  {signal} = {signed_sum(zip(np.r_[C[i], D[i]], names))}\n")
    out.append("\n")
    for name, M, rows, cols in (
        ("A", A, model.states, model.states),
        ("B", B, model.states, model.inputs),
        ("C", C, model.outputs, model.states),
        ("D", D, model.outputs, model.inputs),
    ):
        out.append(matrix_text(name, M, rows, cols))
    out.append("x0 = [" + ", ".join(number(v) for v in model.x0) + "]\n")
    return "".join(out)


def descriptor_text(descriptor) -> str:
    """A summary of the sparse MNA descriptor: its unknowns, signals and the size of each matrix."""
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
