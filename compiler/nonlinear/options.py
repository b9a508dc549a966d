"""The ``.options`` of the operating point, with ngspice 39's defaults.

``reltol``, ``abstol``, ``vntol``, ``gmin``, ``itl1``, ``itl2``, ``gminsteps``,
``srcsteps``, ``temp`` and ``tnom`` are read from the circuit's
``.options`` cards (and ``.temp``), the last setting of each counting, as in
ngspice; a value netc cannot use (a negative tolerance, a fractional
iteration limit) is an error at the card.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

from netc.netlist.circuit import Circuit
from netc.netlist.diagnostics import CircuitError

__all__ = ["Options", "options_of"]


@dataclass(frozen=True)
class Options:
    """How the operating point is found (ngspice 39's names and defaults).

    Attributes
    ----------
    reltol : float
        Relative tolerance of every unknown's change between Newton iterations.
    abstol : float
        Absolute tolerance of a current [A].
    vntol : float
        Absolute tolerance of a voltage [V].
    gmin : float
        The conductance across every junction [S].
    itl1 : int
        Newton iterations of the plain attempt, and of the last one of each homotopy.
    itl2 : int
        Newton iterations of each gmin or source step.
    gminsteps : int
        0: no gmin stepping; 1: ngspice's dynamic gmin stepping; more: that
        many decades of SPICE3's gmin stepping.
    srcsteps : int
        0: no source stepping; 1: Gillespie's adaptive source stepping; more:
        that many equal steps of SPICE3's.
    temp, tnom : float
        The circuit temperature and the models' default measurement temperature [degrees C].
    """

    reltol: float = 1e-3
    abstol: float = 1e-12
    vntol: float = 1e-6
    gmin: float = 1e-12
    itl1: int = 100
    itl2: int = 50
    gminsteps: int = 1
    srcsteps: int = 1
    temp: float = 27.0
    tnom: float = 27.0


_COUNTS = ("itl1", "itl2", "gminsteps", "srcsteps")
_POSITIVE = ("reltol", "abstol", "vntol")


def options_of(circuit: Circuit) -> Options:
    """The `Options` a circuit's ``.options`` and ``.temp`` cards set (the last of each).

    Raises
    ------
    CircuitError
        For a value netc cannot use, at the netlist (the options are kept without their cards' positions).
    """
    names = {f.name for f in fields(Options)}
    given = {}
    for name, value in circuit.options:
        if name in names and not isinstance(value, (str, bool)):
            given[name] = float(value)
    for name in _COUNTS:
        if name in given:
            if given[name] != int(given[name]) or given[name] < 0 or (name.startswith("itl") and given[name] < 1):
                raise CircuitError.at(None, f".options {name}={given[name]:g}: expected a whole number"
                                      f"{' of at least 1' if name.startswith('itl') else ''}")  # fmt: skip
            given[name] = int(given[name])
    for name in _POSITIVE:
        if name in given and not given[name] > 0:
            raise CircuitError.at(None, f".options {name}={given[name]:g}: a tolerance must be positive")
    if "gmin" in given and given["gmin"] < 0:
        raise CircuitError.at(None, f".options gmin={given['gmin']:g}: GMIN must not be negative")
    return Options(**given)
