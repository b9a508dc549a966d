"""The numbering of MNA unknowns and inputs for one circuit."""

from __future__ import annotations

from collections.abc import Sequence
from itertools import chain

import numpy as np

from netc.netlist import elements as el
from netc.netlist.circuit import GROUND, Circuit, stored_elements
from netc.netlist.diagnostics import CircuitError, error
from netc.netlist.element_store import Selection, column, positions_of, selected
from netc.netlist.kinds import KIND_NAMED, KINDS
from netc.netlist.lines import TransmissionLine

__all__ = ["Unknowns", "GROUND_INDEX", "BRANCH_KINDS", "refuse_nonlinear"]

#: the index ground maps to; stamps drop entries in its row or column
GROUND_INDEX = -1

#: element classes whose current is an MNA unknown (``current_unknown`` in `netc.netlist.kinds`)
BRANCH_KINDS = tuple(kind.cls for kind in KINDS if kind.current_unknown)
#: element classes that are inputs: the independent sources (``source`` in `netc.netlist.kinds`)
INPUT_KINDS = tuple(kind.cls for kind in KINDS if kind.source)


def refuse_nonlinear(circuit: Circuit, positions: dict[type, list[int]]) -> None:
    """One positioned error per non-linear kind in the circuit (at its first element), for a linear MNA of it.

    The linear commands never get here with a non-linear circuit: they
    compile its small-signal circuit (`netc.compiler.linearize`). What asks
    for the MNA of the non-linear circuit itself (a transient) is refused.

    ``positions`` maps each element class to its positions in the netlist.
    """
    problems = []
    for cls, found in positions.items():
        kind = KIND_NAMED[cls.kind]
        if kind.nonlinear:
            element = stored_elements(circuit)[found[0]]
            problems.append(error(element.span, f"{element.name}: {kind.plural} are non-linear, and this analysis "
                                  "needs the circuit's own non-linear equations, which netc does not solve here yet",
                                  "netc op finds the operating point; compile, tf, impedance, ac, ode, realize, "
                                  "discretize and batch work on the small-signal model at it"))  # fmt: skip
    if problems:
        raise CircuitError(*problems)


class Unknowns:
    """Indices of the unknowns x and inputs u of a circuit's MNA equations.

    x holds the non-ground node voltages in the circuit's node order, then
    the currents of inductors, voltage sources, E, H and op-amp outputs,
    transmission lines' port 1 (and behavioural voltage sources) in netlist
    order, then each transmission line's port-2 current ``i(T1.2)``. u holds the
    independent sources in netlist order.

    Every linear model numbers its unknowns here, so a circuit with a
    non-linear element is refused here with one error per kind, unless
    ``nonlinear`` says the caller is the non-linear system
    (``netc.compiler.nonlinear``), which numbers the same unknowns first.
    """

    def __init__(self, circuit: Circuit, *, nonlinear: bool = False):
        self.circuit = circuit
        self._elements = stored_elements(circuit)  # (a big netlist's plain cards as columns: `selected`)
        self._positions = positions_of(self._elements)  # element class -> positions in the netlist
        if not nonlinear:
            refuse_nonlinear(circuit, self._positions)
        n = len(circuit.nodes)
        self._node = dict(zip(map(str.lower, circuit.nodes), range(n)))
        self._node.update(zip(circuit.nodes, range(n)))  # the circuit's own spelling
        self._node.update({GROUND: GROUND_INDEX, "gnd": GROUND_INDEX, "GND": GROUND_INDEX})
        branch_names = column(self.of(*BRANCH_KINDS), "name")
        branch_names += [f"{e.name}.2" for e in self.of(TransmissionLine)]  # a line's port-2 current
        self._branch = {name.lower(): n + j for j, name in enumerate(branch_names)}
        self.sources: tuple[el.IndependentSource, ...] = tuple(self.of(*INPUT_KINDS))
        self._input = {e.name.lower(): j for j, e in enumerate(self.sources)}
        self.names: tuple[str, ...] = tuple(f"v({node})" for node in circuit.nodes) + tuple(
            f"i({name})" for name in branch_names
        )

    @property
    def kinds(self) -> tuple[type, ...]:
        """The element classes of the circuit, in the order they first appear."""
        return tuple(self._positions)

    def of(self, *kinds: type) -> Sequence[el.Element]:
        """The circuit's elements of the given (concrete) classes, in netlist order.

        Found from one pass over the netlist, grouped by class: for a large
        circuit a scan with ``isinstance`` per element and per question costs more
        than the rest of the assembly. Plain cards kept as columns come as a
        `netc.netlist.element_store.Selection`, whose fields `column` reads
        without making their objects.
        """
        groups = [self._positions[kind] for kind in kinds if kind in self._positions]
        positions = groups[0] if len(groups) == 1 else sorted(chain.from_iterable(groups))
        return selected(self._elements, positions)

    @property
    def size(self) -> int:
        return len(self.names)

    @property
    def node_count(self) -> int:
        return len(self.circuit.nodes)

    @property
    def inputs(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.sources)

    def node(self, name: str) -> int:
        """Index of node ``name`` (GROUND_INDEX for ground); KeyError when there is none."""
        return self._node[name.lower()]

    def branch(self, name: str) -> int:
        """Index of the current unknown of element ``name``; KeyError when it has none."""
        return self._branch[name.lower()]

    def has_branch(self, name: str) -> bool:
        return name.lower() in self._branch

    def input(self, name: str) -> int:
        """Column of source ``name`` in B; KeyError when it is not a source."""
        return self._input[name.lower()]

    def nodes(self, elements: Sequence[el.Element], attribute: str) -> np.ndarray:
        """Indices of the node each element names in ``attribute`` (e.g. ``"n_pos"``).

        Plain cards kept as columns have their nodes numbered once, for the
        topology check and here alike (`netc.netlist.element_store.Elements.node_numbers`).
        """
        if type(elements) is Selection and attribute in ("n_pos", "n_neg"):
            try:
                return elements.node_numbers(attribute, self.circuit.nodes, GROUND)
            except KeyError:  # (a node not in the circuit's spelling: looked up by name below)
                pass
        return self.node_array(column(elements, attribute))

    def node_array(self, names: Sequence[str]) -> np.ndarray:
        """Indices of the named nodes (GROUND_INDEX for ground)."""
        lookup = self._node
        try:
            return np.fromiter(map(lookup.__getitem__, names), dtype=np.int64, count=len(names))
        except KeyError:
            return np.fromiter(map(lookup.__getitem__, map(str.lower, names)), dtype=np.int64, count=len(names))

    def branches(self, elements: Sequence[el.Element]) -> np.ndarray:
        """Indices of the elements' current unknowns."""
        names = column(elements, "name")
        return np.fromiter(map(self._branch.__getitem__, map(str.lower, names)), dtype=np.int64, count=len(names))

    def inputs_of(self, elements: Sequence[el.Element]) -> np.ndarray:
        """Columns of the sources in B."""
        names = column(elements, "name")
        return np.fromiter(map(self._input.__getitem__, map(str.lower, names)), dtype=np.int64, count=len(names))
