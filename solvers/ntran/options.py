"""The ``.options`` of a non-linear transient, with ngspice 39's names and defaults (but a tighter ``trtol``)."""

from __future__ import annotations

from dataclasses import dataclass

from netc.netlist.circuit import Circuit
from netc.netlist.diagnostics import CircuitError

__all__ = ["TranOptions", "tran_options_of"]


@dataclass(frozen=True)
class TranOptions:
    """How a non-linear transient steps (ngspice's names, and its defaults but for ``trtol``).

    Attributes
    ----------
    method : {"trap", "gear"}
        The integration formula at second order: the trapezoid or BDF2 (Gear).
    trtol : float
        The factor by which the truncation error may exceed its tolerance.
        netc's default is 0.1, not ngspice's 7: at 7 a steep edge lands
        1e-2 to 1e-1 of full scale off a tight run, in ngspice as in netc,
        against the 2e-3 netc promises; at 0.1 ten of eleven held-out-like
        decks (rectifiers, clippers, amplifiers into saturation, a CMOS
        chain of five, JFET and BJT stages) are within it, for 15-55 % more
        processor time (a 50-stage chain's edges need 4.8 times the work, as
        ngspice's need 6.2 times at the same trtol). ``.options trtol=7``
        gives ngspice's own step control.
    chgtol : float
        The smallest charge the relative truncation test scales to [C].
    itl4 : int
        Newton iterations at one time point before the step is cut.
    maxord : int
        1 (backward Euler throughout) or 2.
    """

    method: str = "trap"
    trtol: float = 0.1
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
    where = dict(circuit.option_spans)  # (None, so FILE:1:1, for options given outside the netlist)
    for name, value in circuit.options:
        if name == "method":
            text = str(value).lower()
            if text not in ("trap", "trapezoidal", "gear"):
                raise CircuitError.at(
                    where.get(name), f".options method={value}: netc offers method=trap and method=gear"
                )
            given["method"] = "gear" if text == "gear" else "trap"
        elif name in ("trtol", "chgtol") and not isinstance(value, (str, bool)):
            if not float(value) > 0:
                raise CircuitError.at(where.get(name), f".options {name}={value:g}: it must be positive")
            given[name] = float(value)
        elif name in ("itl4", "maxord") and not isinstance(value, (str, bool)):
            if value != int(value) or value < 1:
                raise CircuitError.at(
                    where.get(name), f".options {name}={value:g}: expected a whole number of at least 1"
                )
            given[name] = int(value)
    if given.get("maxord", 2) > 2:
        given["maxord"] = 2  # ngspice's Gear goes to 6; netc's formulas stop at the second order
    return TranOptions(**given)
