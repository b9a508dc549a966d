"""The circuit as a graph, and the checks its topology must pass before any matrix exists.

Every element is zero, one or two branches, each with a role its kind
gives (``passive``, ``voltage``, ``current``, ``sense``, ``nullator``,
``norator``: see `netc.netlist.kinds`).

A loop made only of branches that fix a voltage (``voltage``, ``nullator``)
over-determines it; a cutset made only of branches that fix a current
(``current``, ``sense``, ``nullator``) leaves the voltages beyond it
undefined. Both are decided exactly, with union-find over the node names;
networkx finds the loop to name when there is one.

References: L. O. Chua and P.-M. Lin, *Computer-Aided Analysis of
Electronic Circuits*, Prentice-Hall, 1975, ch. 2 and 4.
"""

from __future__ import annotations

from collections import Counter
from operator import itemgetter

from .branch_columns import branch_columns
from .circuit import GROUND, Circuit, stored_elements
from .diagnostics import Diagnostic, Span, error, warning
from .element_store import Elements
from .elements import VCCS, Element, OpAmp, VoltageSource
from .kinds import CONDUCTING, KIND_NAMED, KINDS, VOLTAGE_DEFINED
from .semiconductors import Mosfet

__all__ = ["build_graph", "check_topology", "dc_floating_nodes", "branches", "NodeSets"]

_SHOWN_NODES = 8
#: circuits of this many elements or more are checked with numpy where they can be (`_check_columns`)
_COLUMNS_FROM = 5000
#: loops named one by one; the rest are counted
_MAX_LOOPS = 100
#: class -> role, for the kinds that are always one branch n+ -> n- of one role (the quick case of `_items`)
_SINGLE_BRANCH = {
    kind.cls: kind.branches[0].role
    for kind in KINDS
    if len(kind.branches) == 1
    and kind.branches[0].unless is None
    and (kind.branches[0].pos, kind.branches[0].neg) == ("n_pos", "n_neg")
}


def branches(element: Element) -> list[tuple[str, str, str]]:
    """The branches of ``element`` as ``(node, node, role)``, from its kind (`netc.netlist.kinds`); K has none."""
    return KIND_NAMED[element.kind].branches_of(element)


def build_graph(circuit: Circuit):
    """The circuit as a ``networkx.MultiGraph`` whose edges are keyed by element name.

    Nodes are the circuit's node names and ``"0"``; each element's main
    branch is an edge ``(n+, n-, key=name)`` with attributes ``element`` and
    ``role`` (see the module docstring). The sensing ports of E, G and
    op-amps are edges keyed ``"NAME:in"``; K has no edge.

    Examples
    --------
    >>> from netc.netlist.frontend import parse
    >>> g = build_graph(parse("rc\\nV1 1 0 1\\nR1 1 2 1k\\nC1 2 0 1u\\n"))
    >>> sorted(g.edges(keys=True))
    [('0', '1', 'V1'), ('0', '2', 'C1'), ('1', '2', 'R1')]
    """
    import networkx as nx

    graph = nx.MultiGraph()
    graph.add_node(GROUND)
    graph.add_nodes_from(circuit.nodes)
    for element in circuit.elements:
        for index, (a, b, role) in enumerate(branches(element)):
            key = element.name if index == 0 else f"{element.name}:in"
            graph.add_edge(a, b, key=key, element=element, role=role)
    return graph


class NodeSets:
    """Union-find over nodes: names here, any hashable key (a node index, ground -1) for other callers."""

    __slots__ = ("parent",)

    def __init__(self, parent: dict[str, str] | None = None):
        self.parent = dict(parent) if parent else {}

    def find(self, node: str) -> str:
        parent = self.parent
        root = parent.setdefault(node, node)
        while root != parent[root]:
            parent[root] = parent[parent[root]]
            root = parent[root]
        return root

    def union(self, a: str, b: str) -> bool:
        """Join the sets of a and b; False when they were already one."""
        ra, rb = self.find(a), self.find(b)
        if ra == rb:
            return False
        self.parent[ra] = rb
        return True

    def union_all(self, pairs) -> int:
        """Join each pair's sets (`union` with `find` inlined, for big circuits); the number of joins made."""
        parent = self.parent
        joins = 0
        for a, b in pairs:
            ra = parent.setdefault(a, a)
            while ra != parent[ra]:
                parent[ra] = ra = parent[parent[ra]]
            rb = parent.setdefault(b, b)
            while rb != parent[rb]:
                parent[rb] = rb = parent[parent[rb]]
            if ra != rb:
                parent[ra] = rb
                joins += 1
        return joins


def _label(element: Element, role: str) -> str:
    if role == "nullator":
        return f"the inputs of {element.name}"
    if role == "sense" and isinstance(element, Mosfet):
        return f"the gate of {element.name}"
    if role == "sense":
        return f"the sensing input of {element.name}"
    return element.name


def _names(labels: list[str]) -> str:
    labels = list(dict.fromkeys(labels))
    return labels[0] if len(labels) == 1 else ", ".join(labels[:-1]) + " and " + labels[-1]


def _nodes(nodes: list[str], singular: str, plural: str) -> str:
    """``node 5 is`` / ``nodes 5, 6 are``, with long lists shortened."""
    shown = ", ".join(nodes[:_SHOWN_NODES]) + (
        f" and {len(nodes) - _SHOWN_NODES} more" if len(nodes) > _SHOWN_NODES else ""
    )
    return f"node {shown} {singular}" if len(nodes) == 1 else f"nodes {shown} {plural}"


def _voltage_loops(elements, items, diagnostics: list[Diagnostic]) -> None:
    """An error for each loop of voltage-defined branches; past `_MAX_LOOPS` one more error counts the rest.

    Elements are looked up only to be named (a big circuit's store makes
    its objects on the first lookup). (Naming a loop walks the graph of the
    branches met so far, so thousands of parallel sources would cost
    quadratic time.)
    """
    sets, added, loops, last = NodeSets(), [], 0, None
    for index, a, b, role in items:
        if role not in VOLTAGE_DEFINED:
            continue
        if a == b:
            element = elements[index]
            if role == "nullator":
                diagnostics.append(error(element.span, f"{element.name}: both inputs of the ideal op-amp are node {a!r}, so its output is undefined",
                                         "connect in+ and in- to different nodes"))  # fmt: skip
            else:
                diagnostics.append(error(element.span, f"{element.name} is shorted onto itself: both its nodes are {a!r}",
                                         "a voltage source needs two different nodes"))  # fmt: skip
            continue
        if not sets.union(a, b):
            loops += 1
            last = index
            if loops > _MAX_LOOPS:
                continue
            order = {k: at for at, (k, _, _, _) in enumerate(added)}
            loop = sorted(_loop(added, a, b), key=lambda member: order[member[0]]) + [(index, role)]
            members = [(elements[k], r) for k, r in loop]
            labels = [_label(e, r) for e, r in members]
            if all(isinstance(e, VoltageSource) for e, _ in members):
                message = f"{_names(labels)} form a loop of voltage sources; remove one or add a series resistance"
            else:
                message = (f"{_names(labels)} form a loop of branches that each fix a voltage (sources, controlled-source "
                           "outputs, ideal op-amp inputs); remove one or add a series resistance")  # fmt: skip
            diagnostics.append(error(elements[index].span, message))
        added.append((index, a, b, role))
    if loops > _MAX_LOOPS:
        closing = elements[last]
        diagnostics.append(error(closing.span, f"... and {loops - _MAX_LOOPS} more loops of voltage-defined branches, "
                                 f"the last closed by {closing.name}", "fix the loops above first"))  # fmt: skip


def _loop(added, a: str, b: str) -> list[tuple[int, str]]:
    """The voltage-defined branches on a path from a to b, as ``(index of the element, role)`` (networkx, on the
    small voltage graph)."""
    import networkx as nx

    graph = nx.MultiGraph()
    for index, x, y, role in added:
        graph.add_edge(x, y, key=index, index=index, role=role)
    path = nx.shortest_path(graph, a, b)
    found = []
    for u, v in zip(path, path[1:]):
        data = next(iter(graph[u][v].values()))
        found.append((data["index"], data["role"]))
    return found


def _items(elements) -> list[tuple[int, str, str, str]]:
    """Every branch as ``(index of its element, node, node, role)``, in netlist order.

    (Indices rather than elements keep the tuples out of the garbage collector's sight.)
    """
    items = []
    append = items.append
    single = _SINGLE_BRANCH
    for index, element in enumerate(elements):
        role = single.get(type(element))
        if role is not None:
            append((index, element.n_pos, element.n_neg, role))
        else:
            items.extend((index, a, b, r) for a, b, r in branches(element))
    return items


def check_topology(circuit: Circuit) -> list[Diagnostic]:
    """Errors and warnings about the circuit's graph, each at the card of an element involved.

    Checked: there are elements and a ground node; every part is connected
    to ground; no loop of voltage-defined branches (including a source
    shorted onto itself); no cutset of current-defined branches; nodes with a
    single connection (a warning).
    """
    elements = stored_elements(circuit)  # (a big circuit's blocks of plain cards are checked as columns)
    if not elements:
        return [
            error(
                Span(circuit.file, 1, 1), "the netlist has no elements", "the first line is the title; cards follow it"
            )
        ]
    if len(elements) >= _COLUMNS_FROM or type(elements) is Elements:  # (a store's columns: its objects unmade)
        found = _check_columns(circuit)
        if found is not None:
            return found
    items = _items(elements)
    if not any(a == GROUND or b == GROUND for _, a, b, _ in items):
        return [
            error(elements[0].span, "no element connects to ground (node 0)", "SPICE circuits need a node 0 (or gnd)")
        ]
    diagnostics: list[Diagnostic] = []
    _voltage_loops(elements, items, diagnostics)
    joined = NodeSets()
    joins = joined.union_all([(a, b) for _, a, b, role in items if role in CONDUCTING])
    others = [item for item in items if item[3] not in CONDUCTING]
    for _, a, b, _ in others:
        joined.find(a)
        joined.find(b)
    if len(joined.parent) - joins > 1:
        _cut_off(circuit, items, joined, others, diagnostics)
    diagnostics.extend(_dangling(elements, items))
    return diagnostics


def _check_columns(circuit: Circuit) -> list[Diagnostic] | None:
    """`check_topology` of a big circuit of single-branch elements, with numpy; None for any other circuit.

    The same checks on node numbers: ground, voltage-defined loops (on
    those branches alone), connectedness (connected components of the
    conducting branches) and connection counts; a circuit with a part cut
    off gets None, so that `check_topology` names the part.
    """
    import numpy as np
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    elements = stored_elements(circuit)
    nodes = circuit.nodes
    names = (GROUND, *nodes)  # node number -> name
    number = dict(zip(names, range(len(names))))
    if len(number) != len(names):
        return None
    try:
        if type(elements) is Elements:  # (its blocks' nodes numbered from their words, none made; ground -1)
            index, roles, a, b = elements.numbered_branches(nodes, GROUND, _SINGLE_BRANCH)
            a += 1
            b += 1
        else:
            index, pos, neg, roles = branch_columns(elements, _SINGLE_BRANCH)
            a = np.fromiter(map(number.__getitem__, pos), np.int64, len(pos))
            b = np.fromiter(map(number.__getitem__, neg), np.int64, len(neg))
    except KeyError:  # a node the circuit does not list
        return None
    codes = {role: k for k, role in enumerate(sorted(set(roles)))}
    role = np.fromiter(map(codes.__getitem__, roles), np.int64, len(roles))
    if not (a == 0).any() and not (b == 0).any():
        return [
            error(elements[0].span, "no element connects to ground (node 0)", "SPICE circuits need a node 0 (or gnd)")
        ]
    diagnostics: list[Diagnostic] = []
    voltage = np.flatnonzero(np.isin(role, [codes[r] for r in VOLTAGE_DEFINED if r in codes])).tolist()
    _voltage_loops(elements, [(index[k], names[a[k]], names[b[k]], roles[k]) for k in voltage], diagnostics)
    size = len(number)
    touched = np.zeros(size, bool)
    touched[a], touched[b] = True, True
    conducting = np.isin(role, [codes[r] for r in CONDUCTING if r in codes])
    edges = coo_matrix((np.ones(int(conducting.sum())), (a[conducting], b[conducting])), shape=(size, size))
    _, labels = connected_components(edges, directed=False)
    labels = labels[touched]
    if labels.size and (labels != labels[0]).any():  # (more than one component: a part cut off)
        return None
    counts = np.bincount(a, minlength=size) + np.bincount(b, minlength=size)
    lonely = (counts == 1) & (np.arange(size) != 0)
    if "passive" in codes:
        for k in np.flatnonzero((role == codes["passive"]) & (lonely[a] | lonely[b])).tolist():
            element = elements[index[k]]
            for at in (a[k], b[k]):
                if lonely[at]:
                    diagnostics.append(warning(element.span, f"node {names[at]!r} has only one connection ({element.name})",
                                               "a dangling node carries no current; check the node names"))  # fmt: skip
    shorted = [(index[k], names[a[k]], names[b[k]], roles[k]) for k in np.flatnonzero(a == b).tolist()]
    diagnostics.extend(_shorted(elements, shorted))
    return diagnostics


def _cut_off(circuit: Circuit, items, joined: NodeSets, others, diagnostics: list[Diagnostic]) -> None:
    """Report the node groups that only current-defined branches reach, and the parts cut off from ground."""
    whole = NodeSets(joined.parent)
    for _, a, b, _ in others:
        whole.union(a, b)
    ground, ground_group = whole.find(GROUND), joined.find(GROUND)
    groups: dict[str, list[str]] = {}
    for node in circuit.nodes:
        groups.setdefault(joined.find(node), []).append(node)
    cut_by: dict[str, list[tuple[Element, str]]] = {}
    for index, a, b, role in others:
        for root in {joined.find(a), joined.find(b)}:
            cut_by.setdefault(root, []).append((circuit.elements[index], role))
    floating: dict[str, list[str]] = {}
    defined = _defined_by_transconductance(circuit.elements, joined, ground_group, groups)
    for root, nodes in groups.items():
        if root == ground_group or root in defined:
            continue
        if whole.find(root) != ground:
            floating.setdefault(whole.find(root), []).extend(nodes)
            continue
        boundary = cut_by[root]
        labels = [_label(e, r) for e, r in boundary]
        which = "which fixes its current" if len(set(labels)) == 1 else "which fix their currents"
        diagnostics.append(error(boundary[0][0].span,
            f"{_nodes(nodes, 'reaches', 'reach')} the rest of the circuit only through {_names(labels)}, {which}: "
            "the voltage there is undefined", "add a resistance from there to ground"))  # fmt: skip
    first: dict[str, int] = {}  # the first element of each floating part, found in one pass
    if floating:
        for index, a, _, _ in items:
            first.setdefault(whole.find(a), index)
    for root, nodes in floating.items():
        element = circuit.elements[first[root]]
        diagnostics.append(error(element.span, f"{_nodes(nodes, 'is', 'are')} not connected to ground",
                                 "connect this part of the circuit to node 0"))  # fmt: skip


def _defined_by_transconductance(
    elements, joined: NodeSets, ground_group: str, groups: dict[str, list[str]]
) -> set[str]:
    """The cut-off node groups whose voltages VCCSs still define, as the roots of `joined`.

    A group that only current-defined branches reach has one unknown more
    than conducting branches fix, its level, and one equation, the sum of
    the currents the boundary branches draw from it (its KCL). A VCCS whose
    output crosses one group's boundary puts the voltage it senses into that
    group's KCL, and when its sensing port crosses another group's boundary,
    that group's level. The gyrator (two VCCSs) fed by a current source at
    one port is the classic case: the port's level is set by the current
    the other VCCS draws from the other port. The groups are defined when
    every level can be paired with its own KCL (a bipartite matching); the
    grounded group, whose voltages its own equations fix, lends an equation
    for each it borrows (a VCCS sensing a level into it, another drawing its
    voltage into a cut-off KCL). The levels the maximum matching leaves
    unpaired are the ones really undefined.
    """
    pool = joined.find(GROUND)
    roots = [root for root in groups if root != ground_group]
    crossing: list[tuple[set[str], set[str]]] = []
    for element in elements:
        if type(element) is not VCCS or element.transconductance == 0:
            continue
        out = _crossed(joined, element.n_pos, element.n_neg, pool)
        sensed = _crossed(joined, element.nc_pos, element.nc_neg, pool)
        if out and sensed:
            crossing.append((out, sensed))
    if not crossing:
        return set()
    import networkx as nx

    graph = nx.Graph()
    rows = [("kcl", root) for root in roots] + [("lent", k) for k in range(len(roots))]
    graph.add_nodes_from(rows, bipartite=0)
    graph.add_nodes_from([("level", root) for root in roots] + [("borrowed", k) for k in range(len(roots))])
    for k in range(len(roots)):
        graph.add_edge(("lent", k), ("borrowed", k))  # the loan not taken
    for out, sensed in crossing:
        for group in out:
            for other in sensed:
                if group != pool and other != pool:
                    graph.add_edge(("kcl", group), ("level", other))
                elif group != pool:
                    graph.add_edges_from((("kcl", group), ("borrowed", k)) for k in range(len(roots)))
                elif other != pool:
                    graph.add_edges_from((("lent", k), ("level", other)) for k in range(len(roots)))
    matching = nx.bipartite.hopcroft_karp_matching(graph, top_nodes=rows)
    return {root for root in roots if ("level", root) in matching}


def _crossed(joined: NodeSets, a: str, b: str, pool: str) -> set[str]:
    """The groups a branch a-b brings in: each cut-off group whose boundary it
    crosses (a level cancels when both ends are in its group), and the
    grounded group ``pool`` when an end is one of its nodes other than ground.
    """
    ra, rb = joined.find(a), joined.find(b)
    found = {root for root in (ra, rb) if root != pool} if ra != rb else set()
    if any(node != GROUND and root == pool for node, root in ((a, ra), (b, rb))):
        found.add(pool)
    return found


def _dangling(elements, items) -> list[Diagnostic]:
    """Warnings for R, C or L ends that nothing else touches, and for elements shorted onto one node.

    (A node only a source output reaches is a fine place to read a voltage;
    one only a current or sensing branch reaches is a cutset error already.)
    """
    counts = Counter(map(itemgetter(1), items))
    counts.update(map(itemgetter(2), items))
    lonely = {node for node, count in counts.items() if count == 1 and node != GROUND}
    found = []
    for index, a, b, role in items if lonely else ():
        for node in (a, b):
            if node in lonely and role == "passive":
                element = elements[index]
                found.append(warning(element.span, f"node {node!r} has only one connection ({element.name})",
                                     "a dangling node carries no current; check the node names"))  # fmt: skip
    return found + _shorted(elements, [item for item in items if item[1] == item[2]])


def _shorted(elements, shorted) -> list[Diagnostic]:
    """Warnings for the elements whose branches ``shorted`` (items of `_items`) have both ends on one node."""
    found = []
    devices = Counter(index for index, *_ in shorted)
    for index, a, _, role in shorted:
        element = elements[index]
        if len(KIND_NAMED[element.kind].branches) > 1:  # a device: only when every junction is shorted
            if devices.pop(index, 0) == len(KIND_NAMED[element.kind].branches):
                found.append(
                    warning(element.span, f"{element.name} has every terminal on node {a!r}; it has no effect")
                )
        elif role not in VOLTAGE_DEFINED and not isinstance(element, OpAmp):
            found.append(warning(element.span, f"{element.name} has both terminals on node {a!r}; it has no effect"))
    return found


def dc_floating_nodes(circuit: Circuit) -> list[list[str]]:
    """Groups of nodes with no DC path to ground, in order of first appearance.

    At DC capacitors, current sources (I, F, G), sensing ports and ideal
    op-amp inputs are open; R, L, V, E and H outputs and op-amp outputs
    conduct. The solvers use this to explain a singular operating point.

    Examples
    --------
    >>> from netc.netlist.frontend import parse
    >>> dc_floating_nodes(parse("t\\nV1 1 0 1\\nC1 1 2 1u\\nC2 2 3 1u\\nR1 3 0 1k\\nC3 1 4 1u\\nC4 4 0 1u\\n"))
    [['2'], ['4']]
    """
    pairs = [(a, b) for element in circuit.elements if KIND_NAMED[element.kind].tree != "C"
             for a, b, role in branches(element) if role in CONDUCTING]  # fmt: skip
    sets = NodeSets()
    joins = sets.union_all(pairs)
    if len(sets.parent) - joins == 1 and len(sets.parent) == len(circuit.nodes) + 1:
        return []  # one set holding every node and ground
    ground = sets.find(GROUND)
    groups: dict[str, list[str]] = {}
    for node in circuit.nodes:
        root = sets.find(node)
        if root != ground:
            groups.setdefault(root, []).append(node)
    return list(groups.values())
