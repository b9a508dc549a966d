"""Hidden modes and the Kalman decomposition as text: ranks, tolerances, the modes and the states that carry them."""

from __future__ import annotations

from .model import matrix_text, model_text
from .terms import complex_number, number

__all__ = ["hidden_mode_text", "kalman_text"]

#: models with more states than this show their controllability and observability matrices as sizes only
SHOWN = 12


def hidden_mode_text(mode) -> str:
    """``-2 (uncontrollable; carried by v_C1 67%, i_L1 33%)``: the value, its multiplicity, how it hides, where.

    >>> from netc.compiler.lti.controllability import HiddenMode
    >>> hidden_mode_text(HiddenMode(-1 + 2j, 2, True, True, (("v_C1", 0.75), ("i_L1", 0.25))))
    '-1 ± 2j x2 (uncontrollable and unobservable; carried by v_C1 75%, i_L1 25%)'
    """
    count = f" x{mode.multiplicity}" if mode.multiplicity > 1 else ""
    where = ", ".join(f"{s} {100 * w:.0f}%" for s, w in mode.weights if s in mode.states)
    value = complex_number(mode.value, conjugates=True)
    return f"{value}{count} ({mode.kind}" + (f"; carried by {where})" if where else ")")


def _matrix(name: str, matrix, rows, cols) -> str:
    if len(rows) > SHOWN or len(cols) > SHOWN * max(1, len(cols) // max(len(rows), 1)):
        return f"{name}: {matrix.shape[0]}x{matrix.shape[1]} (use --format json for its entries)\n"
    return matrix_text(name, matrix, rows, cols)


def _power(k: int) -> str:
    return "" if k == 0 else ("A " if k == 1 else f"A^{k} ")


def _part_text(part, label: str, noun: str, model) -> str:
    n = part.size
    kept, dropped = part.margin
    lines = [
        f"{label}: rank {part.rank} of {n} (orthogonal staircase on the balanced model, tolerance "
        f"{number(part.tolerance)} = rtol {number(part.rtol)} x the scale of A and {'B' if noun == 'uncontrollable' else 'C'}; "
        f"smallest kept {number(kept)}, largest dropped {number(dropped)})\n"
    ]
    if noun == "uncontrollable":
        cols = [f"{_power(k)}{u}" for k in range(n) for u in model.inputs]
        lines.append(_matrix("  [B AB ... A^(n-1)B]", part.matrix, model.states, cols))
    else:
        rows = [f"{y} {_power(k)}".strip() for k in range(n) for y in model.outputs]
        lines.append(_matrix("  [C; CA; ...; CA^(n-1)]", part.matrix, rows, model.states))
    modes = "; ".join(hidden_mode_text(m) for m in part.modes) or "none"
    lines.append(f"  {noun} modes: {modes}\n")
    return "".join(lines)


def kalman_text(model, decomposition) -> str:
    """What ``netc realize --form kalman`` prints: both subspaces, the four parts, the hidden modes, the minimal model."""
    n = model.shape[0]
    out = [f"{model.title}\n" if model.title else ""]
    out.append(f"states ({n}): {', '.join(model.states) or 'none'}\n")
    out.append(f"inputs: {', '.join(model.inputs) or 'none'}; outputs: {', '.join(model.outputs) or 'none'}\n\n")
    out.append(_part_text(decomposition.controllability, "controllability", "uncontrollable", model))
    out.append(_part_text(decomposition.observability, "observability", "unobservable", model))
    d = decomposition.dimensions
    out.append(
        "\nKalman parts: controllable and observable {}, controllable but unobservable {}, "
        "uncontrollable but observable {}, uncontrollable and unobservable {}\n".format(
            d["controllable_observable"],
            d["controllable_unobservable"],
            d["uncontrollable_observable"],
            d["uncontrollable_unobservable"],
        )
    )
    if decomposition.hidden:
        out.append("hidden modes (not in the transfer functions):\n")
        for mode in decomposition.hidden:
            elements = f" -> {', '.join(mode.elements)}" if mode.elements else ""
            out.append(f"  {hidden_mode_text(mode)}{elements}\n")
    else:
        out.append("hidden modes: none (the model is minimal)\n")
    minimal = decomposition.minimal
    out.append(f"\nminimal realization ({minimal.shape[0]} state{'s' if minimal.shape[0] != 1 else ''}):\n")
    out.append(model_text(minimal).lstrip("\n").split("\n", 1)[1] if minimal.title else model_text(minimal))
    return "".join(out)
