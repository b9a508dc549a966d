"""The error of an operating point that did not converge: what was tried, how far it got, what did not settle."""

from __future__ import annotations

import numpy as np

from netc.compiler.nonlinear.system import NonlinearSystem
from netc.netlist.diagnostics import CircuitError, error

from .homotopy import Search

__all__ = ["not_converged", "structurally_singular"]

_SHOWN = 4


def structurally_singular(system: NonlinearSystem) -> CircuitError | None:
    """The error naming what the equations leave undetermined whatever the unknowns, or None.

    A matrix whose pattern has no full matching is singular for every value
    of its entries: a loop of voltage sources and inductors, a current that
    no equation holds. Neither GMIN stepping (which adds to node diagonals,
    already in the pattern) nor source stepping changes the pattern, so
    ngspice's search could only fail; the circuit is refused at once, with
    the error a linear circuit gets (`netc.solvers.singular`).
    """
    import scipy.sparse as sp
    from scipy.sparse.csgraph import structural_rank

    pattern = system.pattern
    # the pattern's CSC arrays read as CSR are its transpose, of the same structural rank, with no conversion
    ones = sp.csr_matrix((np.ones(pattern.count), pattern.rows, pattern.indptr), shape=(pattern.size,) * 2)
    if not pattern.size or structural_rank(ones) == pattern.size:
        return None
    try:
        groups = _singular(system, np.zeros(pattern.size))[0]
    except (ArithmeticError, ValueError):  # a behavioural function out of its domain at zero
        return None
    from netc.solvers.singular import singular_error

    return singular_error(system.unknowns, groups) if groups else None


def not_converged(system: NonlinearSystem, found: Search) -> CircuitError:
    """A `CircuitError` at the card of the device that settled least, naming the strategies and the unknowns.

    The message says each strategy tried and where it stopped (the number of
    Newton iterations, the GMIN reached, the fraction of the sources); the
    hint names the unknowns that still moved most in the last iteration and
    the devices on them or still limiting their steps. A singular matrix
    adds the errors that name the unknowns it leaves undetermined.
    """
    tried = ", ".join(f"{a.name} ({a.reached})" for a in found.attempts)
    last = next((a.last for a in reversed(found.attempts) if a.last is not None), None)
    moved = _moved(system, last.step) if last is not None and last.step is not None else []
    singular = _singular(system, found.state.x) if last is not None and "singular" in last.problem else ([], [])
    touched = [k for k, _ in moved] + [int(k) for group in singular[0] for k in group]
    devices = list(dict.fromkeys((last.limited if last is not None else []) + _devices_on(system, touched)))
    element = _first(system, devices)
    message = f"the DC operating point did not converge: tried {tried}"
    if last is not None and last.problem:
        message += f"; the last attempt stopped: {last.problem}"
    hints = []
    if moved:
        shown = ", ".join(f"{system.unknowns[k]} by {_amount(system, k, step)}" for k, step in moved[:_SHOWN])
        hints.append(f"still moving: {shown}")
    if devices:
        hints.append(
            "devices that did not settle: " + ", ".join(devices[:_SHOWN]) + ("..." if len(devices) > _SHOWN else "")
        )
    hints.append("give a .nodeset near the expected operating point, or check the circuit for a missing bias path")
    diagnostics = [error(element.span if element is not None else None, message, "; ".join(hints))]
    return CircuitError(*diagnostics, *singular[1])


def _moved(system: NonlinearSystem, step: np.ndarray) -> list[tuple[int, float]]:
    """The unknowns that moved most beyond their tolerance in the last iteration, largest first."""
    options = system.options
    tolerance = np.where(system.voltages, options.vntol, options.abstol)
    weight = np.abs(step) / tolerance
    order = np.argsort(-weight)
    return [(int(k), float(step[k])) for k in order[:_SHOWN] if weight[k] > 1 and np.isfinite(weight[k])]


def _amount(system: NonlinearSystem, k: int, step: float) -> str:
    return f"{step:.3g} {'V' if system.voltages[k] else 'A'}"


def _devices_on(system: NonlinearSystem, unknowns: list[int]) -> list[str]:
    found = []
    for k in unknowns:
        for group in system.groups:
            found += [name for name, nodes in zip(group.names, group.nodes) if k in nodes]
        for source in system.behavioural:
            if k in source.rows or k in source.controls:
                found.append(source.name)
    return found


def _first(system: NonlinearSystem, names: list[str]):
    elements = {e.name: e for e in system.circuit.elements}
    for name in names:
        if name in elements:
            return elements[name]
    return next((e for e in system.circuit.elements if e.name in {n for g in system.groups for n in g.names}),
                system.circuit.elements[0] if system.circuit.elements else None)  # fmt: skip


def _singular(system: NonlinearSystem, x: np.ndarray) -> tuple[list, list]:
    """The groups of unknowns the Jacobian at ``x`` leaves undetermined, and the errors that name them."""
    import scipy.sparse as sp

    from netc.solvers.singular import singular_error, undetermined

    groups = undetermined(sp.csr_array(system.jacobian(x)))
    return groups, (list(singular_error(system.unknowns, groups).diagnostics) if groups else [])
