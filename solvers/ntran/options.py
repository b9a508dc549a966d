"""The ``.options`` of a non-linear transient, with ngspice 39's names and defaults."""

from __future__ import annotations

from dataclasses import dataclass

from netc.netlist.circuit import Circuit
from netc.netlist.diagnostics import CircuitError

__all__ = ["TranOptions", "tran_options_of"]


@dataclass(frozen=True)
class TranOptions:
    """How a non-linear transient steps (ngspice's names and defaults).

    Attributes
    ----------
    method : {"trap", "gear"}
        The integration formula at second order: the trapezoid or BDF2 (Gear).
    trtol : float
        The factor by which ngspice overestimates the truncation error.
    chgtol : float
        The smallest charge the relative truncation test scales to [C].
    itl4 : int
        Newton iterations at one time point before the step is cut.
    maxord : int
        1 (backward Euler throughout) or 2.
    """

    method: str = "trap"
    trtol: float = 7.0
    chgtol: float = 1e-14
    itl4: int = 10
    maxord: int = 2


def tran_options_of(circuit: Circuit) -> TranOptions:
    """The `TranOptions` of the circuit's ``.options`` cards (the last setting of each).

    Raises
    ------
    CircuitError
        For a method netc does not offer or a value it cannot use.
    """
    given = {}
    for name, value in circuit.options:
        if name == "method":
            text = str(value).lower()
            if text not in ("trap", "trapezoidal", "gear"):
                raise CircuitError.at(None, f".options method={value}: netc offers method=trap and method=gear")
            given["method"] = "gear" if text == "gear" else "trap"
        elif name in ("trtol", "chgtol") and not isinstance(value, (str, bool)):
            if not float(value) > 0:
                raise CircuitError.at(None, f".options {name}={value:g}: it must be positive")
            given[name] = float(value)
        elif name in ("itl4", "maxord") and not isinstance(value, (str, bool)):
            if value != int(value) or value < 1:
                raise CircuitError.at(None, f".options {name}={value:g}: expected a whole number of at least 1")
            given[name] = int(value)
    if given.get("maxord", 2) > 2:
        given["maxord"] = 2  # ngspice's Gear goes to 6; netc's formulas stop at the second order
    return TranOptions(**given)
