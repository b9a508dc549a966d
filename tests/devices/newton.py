"""A dense Newton solver for one device in a small linear network, written on the device API alone.

It shows how a solver uses a kind's ``initial``, ``evaluate``, ``limit`` and
``TOPOLOGY``: the device is linearised at its limited control voltages
``x0`` as ``i(x) = i0 + G (x - x0)`` and stamped through the incidence of
its current branches and controls, as ngspice's companion models are.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

__all__ = ["incidence", "solve", "conductance_matrix"]


def incidence(branches, nodes) -> np.ndarray:
    """Nodes x branches: +1 at a branch's plus node, -1 at its minus node."""
    matrix = np.zeros((len(nodes), len(branches)))
    for column, branch in enumerate(branches):
        matrix[nodes.index(branch.plus), column] += 1
        matrix[nodes.index(branch.minus), column] -= 1
    return matrix


def conductance_matrix(nodes, resistors, supplies) -> tuple[np.ndarray, np.ndarray]:
    """Linear resistors ``(a, b, G)`` (``b`` None for ground) and supplies ``(node, G, volts)``
    through a conductance: the matrix and the currents they inject."""
    g, source = np.zeros((len(nodes), len(nodes))), np.zeros(len(nodes))
    for a, b, conductance in resistors:
        i = nodes.index(a)
        g[i, i] += conductance
        if b is not None:
            j = nodes.index(b)
            g[j, j] += conductance
            g[i, j] -= conductance
            g[j, i] -= conductance
    for node, conductance, volts in supplies:
        g[nodes.index(node), nodes.index(node)] += conductance
        source[nodes.index(node)] += volts * conductance
    return g, source


def solve(
    kind,
    devices,
    unknowns: list[str],
    linear: np.ndarray,
    source: np.ndarray,
    *,
    limit_options: Callable = lambda evaluation: {},
    iterations: int = 200,
) -> np.ndarray:
    """Node voltages (grounded nodes at 0) of one instance of ``kind`` (a device module) in the network."""
    nodes = kind.TOPOLOGY.nodes
    solved = [nodes.index(name) for name in unknowns]
    currents = incidence(kind.TOPOLOGY.currents, nodes)
    controls = incidence(kind.TOPOLOGY.controls, nodes).T
    x0, volts = kind.initial(devices), np.zeros(len(nodes))
    for _ in range(iterations):
        ev = kind.evaluate(devices, x0)
        g = ev.conductance[0]
        jacobian = currents @ g @ controls + linear
        constant = currents @ (ev.current[0] - g @ x0[0])
        new = np.zeros(len(nodes))
        new[solved] = np.linalg.solve(jacobian[np.ix_(solved, solved)], (source - constant)[solved])
        x0, limited = kind.limit(devices, (controls @ new)[None, :], x0, **limit_options(ev))
        converged = np.abs(new - volts).max() < 1e-12 * max(1.0, np.abs(new).max()) and not limited[0]
        volts = new
        if converged:
            return volts
    raise AssertionError("Newton did not converge")
