"""The self-check: every symbolic result, at the circuit's own values, must equal the numeric model.

A symbolic answer is only returned once it has been evaluated at the
circuit's values (and, for functions of s, at several random complex s
around the circuit's own rates) and agrees with what the numeric compiler
gives for the same circuit. A disagreement is a `CircuitError` naming the
result and the point, never an answer.

A function of s is compared with a direct solve of the numeric MNA
equations at each point (``mna_reference``): the numeric stamps
(``netc.compiler.mna``), assembled once as dense arrays, and numpy's LU,
independent of the symbolic stamps and elimination it checks, and without
SciPy.
"""

from __future__ import annotations

import random
from collections.abc import Callable
from fractions import Fraction

import numpy as np

from netc.compiler.mna.assemble import DenseMNA
from netc.netlist.diagnostics import CircuitError

from .meanings import Name, exact, named_values
from .symbols import SymbolTable

__all__ = ["element_values", "variable_values", "check_points", "agree", "disagreement", "mna_reference"]

#: how far (relative) a symbolic result evaluated in floating point may be from the numeric one
RTOL = 1e-6


def element_values(table: SymbolTable, circuit) -> dict[Name, Fraction]:
    """Each element and parameter symbol -> the element's or parameter's value in the circuit (exact)."""
    values = {symbol: exact(circuit.element(key).value) for key, symbol in table.symbols.items()}
    values.update({symbol: exact(value) for symbol, value in table.parameters.values()})
    return values


def variable_values(meanings, values: dict, points: np.ndarray) -> np.ndarray:
    """(k, 1 + variables) complex: s at each point, then each variable's value (a meaning evaluated)."""
    values = named_values(values)
    numbers = [m.value(values) for m in meanings]
    return np.column_stack([points] + [np.full(points.shape, v) for v in numbers])


def check_points(rates: np.ndarray, *, count: int = 3, seed: int = 7) -> np.ndarray:
    """``count`` complex s [rad/s] off the axes, at the circuit's typical rate (the geometric mean of
    ``rates``, the magnitudes of its poles and zeros) times a random factor between 1/2 and 2."""
    rates = np.abs(np.asarray(rates, dtype=complex))
    rates = rates[rates > 0]
    scale = float(np.exp(np.mean(np.log(rates)))) if rates.size else 1.0
    chooser = random.Random(seed)
    return np.array(
        [scale * 2 ** chooser.uniform(-1, 1) * np.exp(1j * np.pi * chooser.uniform(0.15, 0.85)) for _ in range(count)]
    )


def agree(symbolic: np.ndarray, numeric: np.ndarray, *, scale: float = 0.0, rtol: float = RTOL) -> bool:
    """Whether two evaluations agree to ``rtol`` of their size (or of ``scale``, for values near zero)."""
    symbolic, numeric = np.asarray(symbolic, complex), np.asarray(numeric, complex)
    if not (np.all(np.isfinite(symbolic)) and np.all(np.isfinite(numeric))):
        return bool(np.array_equal(np.isfinite(symbolic), np.isfinite(numeric)))
    size = np.maximum(np.abs(numeric), scale) + 1e-300
    return bool(np.all(np.abs(symbolic - numeric) <= rtol * size))


def disagreement(what: str, where: str, symbolic, numeric) -> CircuitError:
    """The error a failed self-check raises."""
    return CircuitError.at(
        None,
        f"the symbolic {what} disagrees with the numeric model{where}: {complex(symbolic):.10g} "
        f"against {complex(numeric):.10g}; the symbolic answer is withheld",
        "this is a bug in netc's symbolic path; the numeric results (without --symbolic) are unaffected; please report it",
    )


def first_mismatch(
    evaluate: Callable[[np.ndarray], np.ndarray],
    reference: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]],
    points: np.ndarray,
):
    """The first (point, symbolic, numeric) where ``evaluate`` and ``reference`` disagree, or None.

    ``reference`` gives the numeric values and the size of what each was summed from (its rounding errors
    scale with that, so a value that is exactly zero is matched by a numeric one that is zero to roundoff).
    """
    got, (expected, sizes) = evaluate(points), reference(points)
    scale = max(float(np.max(np.abs(expected), initial=0.0)), float(np.max(sizes, initial=0.0)))
    for p, a, b in zip(points, got, expected):
        if not agree(a, b, scale=1e-9 * scale):
            return p, a, b
    return None


def mna_reference(mna: DenseMNA, output: int, column: int) -> Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]:
    """The numeric value of output ``output`` per unit input ``column`` at complex points, each point one direct
    solve of the dense MNA equations (infinite where s E - A is singular, which a symbolic value then fails),
    with its size: the output row's magnitude times the largest unknown, plus the direct term."""

    def at(s: complex) -> tuple[complex, float]:
        row, direct = mna.C[output] + s * mna.F[output], mna.D[output, column]
        try:
            x = mna.unknowns(s, [column])[:, 0]
        except np.linalg.LinAlgError:
            return complex(np.inf, np.inf), 0.0
        return complex(row @ x + direct), float(np.abs(row).sum() * np.abs(x).max(initial=0.0) + abs(direct))

    def reference(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        values, sizes = zip(*(at(complex(s)) for s in points)) if len(points) else ((), ())
        return np.array(values, dtype=complex), np.array(sizes, dtype=float)

    return reference
