"""`Elements`: a circuit's elements in netlist order, its runs of plain cards kept as columns until asked for.

A big flat netlist is mostly plain R, C, L, V and I cards, which
`netc.netlist.bulk` reads as columns (a `PlainBlock` of rows). Making an
`Element` object and a `Span` of each row is most of what reading such a
netlist would cost, and what the front end checks after flattening needs
only the columns: the names (unique?), the classes present (anything to
expand or bind?), the values (negative?), the nodes (the topology). So a
flattened circuit with blocks keeps them as columns in an `Elements`, among
the elements made one by one, and answers those questions from the columns
(`names`, `classes`, `objects`, `block_values`, `branch_columns`).

The first iteration or index makes every element, in netlist order: the
objects the block reading always made (`netc.netlist.bulk.block_objects`),
made once and kept, so that every reader sees the same objects.
`netc.netlist.circuit.Circuit.elements` is that tuple: a circuit read from
columns is the circuit the card-by-card reading gives, element for element.

The MNA assembly needs the elements grouped by class (`positions_of`) and,
of each group, a few fields as columns: names, nodes, values. `selected`
gives a group as a `Selection`, whose `Selection.column` reads a field from
the block's columns (a field no card sets is its default) and which makes
objects only for the rows it is iterated over: the sources, which are few.
Those objects are kept, and are the ones the first full iteration gives.
The blocks' nodes are numbered once, each node word looked up once, for
the topology check and the assembly alike (`Elements.numbered_branches`,
`Selection.node_numbers`).
"""

from __future__ import annotations

import threading
from collections.abc import Sequence
from dataclasses import MISSING, fields
from itertools import chain
from operator import attrgetter, itemgetter

from .branch_columns import branch_columns
from .bulk import BULK_KINDS, PlainBlock, block_objects, row_objects
from .collector import collector_paused
from .elements import Element
from .kinds import KIND_NAMED
from .records import ELEMENT_KINDS

__all__ = ["Elements", "Selection", "classes_of", "positions_of", "selected", "column"]


def _plain_role(kind: str) -> str:
    """The role of the one branch n+ -> n- of a plain card of ``kind``: every field but its value at its default."""
    cls = ELEMENT_KINDS[kind]
    ((pos, neg, role),) = KIND_NAMED[kind].branches_of(cls("x", "a", "b", **{cls.value_field: 1.0}))
    assert (pos, neg) == ("a", "b")
    return role


#: first letter of a plain card -> the role of its element's branch
_BLOCK_ROLES = {letter: _plain_role(kind) for letter, kind in BULK_KINDS.items()}
#: first letter of a plain card -> its element's class
_BLOCK_CLASSES = {letter: ELEMENT_KINDS[kind] for letter, kind in BULK_KINDS.items()}
#: what a field of a plain card's element holds: its value, or a field's default (a card sets no other)
_VALUE = object()


def _reading(letter: str, attribute: str):
    """`_VALUE` when ``attribute`` of a plain card's element is its value, its default when the card leaves it,
    None when it is no field of the class (a property: read from the objects)."""
    cls = _BLOCK_CLASSES[letter]
    if attribute in (cls.value_field, "value"):
        return _VALUE
    found = {f.name: f.default for f in fields(cls)}.get(attribute, MISSING)
    return None if found is MISSING else (found,)


class Elements(Sequence):
    """The elements of a flattened circuit: objects, and blocks of plain cards as columns in their places.

    Parameters
    ----------
    objects : the elements made one by one, in netlist order
    blocks : each block with the number of ``objects`` that come before it, in order
    spelling : node word as written -> the circuit's spelling; holds every node word of the blocks
    """

    __slots__ = ("_objects", "_blocks", "_spelling", "_made", "_lock", "_classes", "_rows", "_numbers", "_layout")

    def __init__(self, objects: list[Element], blocks: list[tuple[int, PlainBlock]], spelling: dict[str, str]):
        self._objects, self._blocks, self._spelling = objects, blocks, spelling
        self._made: tuple[Element, ...] | None = None
        self._rows: dict[int, Element] = {}  # position -> the object made for a block's row (`at`)
        self._classes: set[type] | None = None
        self._numbers: tuple | None = None  # (nodes, ground, node -> index, id(block) -> its ends, `_row_ends`)
        self._layout: tuple | None = None  # (object index, rows table, row) of every position (`_where`)
        self._lock = threading.Lock()

    def materialized(self) -> tuple[Element, ...]:
        """Every element, in netlist order, as objects: made on the first call, the same tuple after it."""
        with self._lock:
            if self._made is None:
                made: list[Element] = []
                done = taken = 0
                with collector_paused():  # (many objects and no cycles: `netc.netlist.collector`)
                    rows = block_objects([block for _, block in self._blocks], self._spelling)
                    for at, block in self._blocks:
                        made += self._objects[done:at]
                        made += rows[taken : taken + len(block)]
                        done, taken = at, taken + len(block)
                    made += self._objects[done:]
                for position, element in self._rows.items():  # (the objects `at` gave stay the ones read)
                    made[position] = element
                self._made = tuple(made)
                self._objects, self._blocks, self._spelling, self._rows = self._made, [], {}, {}
                self._layout = None
            return self._made

    def __len__(self) -> int:
        return len(self._objects) + sum(len(block) for _, block in self._blocks)

    def __getitem__(self, index):
        if self._made is None and type(index) is int and index >= 0:  # (an element made one by one is at hand)
            for offset, part in self._segments():
                if index < offset + len(part):
                    return part[index - offset] if type(part) is not PlainBlock else self.at([index])[0]
        return self.materialized()[index]

    def __iter__(self):
        return iter(self.materialized())

    def __reduce__(self):
        return tuple, (self.materialized(),)  # (pickled and copied as the elements themselves)

    def __repr__(self) -> str:
        return f"Elements({len(self)} elements, {sum(len(block) for _, block in self._blocks)} of them in columns)"

    @property
    def objects(self) -> list[Element]:
        """The elements made one by one (every element once the blocks are made): all but the blocks' plain cards."""
        return list(self._objects)

    def _segments(self):
        """(the index of its first element, the objects or the block) for each run, in order."""
        done = offset = 0
        for at, block in self._blocks:
            if at > done:
                yield offset, self._objects[done:at]
                offset += at - done
            yield offset, block
            offset += len(block)
            done = at
        if len(self._objects) > done:
            yield offset, self._objects[done:]

    def names(self) -> list[str]:
        """Every element's name, in netlist order."""
        found: list[str] = []
        for _, part in self._segments():
            if type(part) is PlainBlock:
                found += part.rows.names[part.start : part.stop]
            else:
                found += [element.name for element in part]
        return found

    def classes(self) -> set[type]:
        """The classes of the elements (a new set each call)."""
        if self._classes is None:
            found = set(map(type, self._objects))
            for _, block in self._blocks:
                letters = set(map(itemgetter(0), block.rows.names[block.start : block.stop]))
                found.update(ELEMENT_KINDS[BULK_KINDS[letter]] for letter in letters)
            self._classes = found
        return set(self._classes)

    def block_values(self) -> list[float]:
        """The values of the blocks' plain cards (each card's one number: resistance, capacitance... or DC value)."""
        found: list[float] = []
        for _, block in self._blocks:
            found += block.rows.values[block.start : block.stop]
        return found

    def types(self) -> list[type]:
        """Each element's class, in netlist order."""
        found: list[type] = []
        for _, part in self._segments():
            if type(part) is PlainBlock:
                found += map(_BLOCK_CLASSES.__getitem__, map(itemgetter(0), part.rows.names[part.start : part.stop]))
            else:
                found += map(type, part)
        return found

    def _where(self, positions: list[int]):
        """Where the elements at ``positions`` are: the objects' and, per table of rows, the block rows'.

        Returns ``(objects, tables, row)``: ``objects`` the places k in
        ``positions`` that hold an object and those objects; ``tables`` one
        (rows, places, rows' indices) per table of rows the blocks read,
        the places that hold one of its rows; ``row`` maps a place to its
        row. A netlist whose plain cards alternate with devices has as many
        blocks as devices, so each question is answered by class of place in
        a few vectorized steps, not run by run (call with the lock held).
        """
        import numpy as np

        if self._layout is None:
            count = len(self)
            obj, table, row = np.full(count, -1, np.int64), np.full(count, -1, np.int64), np.zeros(count, np.int64)
            tables: dict[int, tuple[int, object]] = {}
            taken = 0
            for offset, part in self._segments():
                stop = offset + len(part)
                if type(part) is PlainBlock:
                    table[offset:stop] = tables.setdefault(id(part.rows), (len(tables), part.rows))[0]
                    row[offset:stop] = np.arange(part.start, part.stop)
                else:
                    obj[offset:stop] = np.arange(taken, taken + len(part))
                    taken += len(part)
            self._layout = (obj, table, row, [rows for _, rows in tables.values()])
        obj, table, row, tables = self._layout
        at = np.asarray(positions, np.int64)
        kinds, which = obj[at], table[at]
        places = np.flatnonzero(kinds >= 0)
        objects = (places.tolist(), list(map(self._objects.__getitem__, kinds[places].tolist())))
        blocks = []
        for t, rows in enumerate(tables):
            held = np.flatnonzero(which == t)
            if held.size:
                blocks.append((rows, held.tolist(), row[at[held]].tolist()))
        return objects, blocks

    def at(self, positions: list[int]) -> list[Element]:
        """The elements at ``positions`` (ascending) as objects, made for those rows only (and kept)."""
        with self._lock:
            if self._made is not None:
                return list(map(self._made.__getitem__, positions))
            made = self._rows
            found: list = [None] * len(positions)
            (places, objects), blocks = self._where(positions)
            for k, element in zip(places, objects):
                found[k] = element
            for rows, places, local in blocks:
                where = list(map(positions.__getitem__, places))
                missing = [k for k, position in enumerate(where) if position not in made]
                if missing:
                    made.update(zip(map(where.__getitem__, missing),
                                    row_objects(rows, list(map(local.__getitem__, missing)), self._spelling)))  # fmt: skip
                for k, position in zip(places, where):
                    found[k] = made[position]
            return found

    def column(self, positions: list[int], attribute: str) -> list:
        """``attribute`` of each element at ``positions`` (ascending), read from the columns where it is a block's."""
        with self._lock:
            found = self._column(positions, attribute)
        return list(map(attrgetter(attribute), self.at(positions))) if found is None else found

    def _column(self, positions: list[int], attribute: str) -> list | None:
        """`column`, or None when ``attribute`` is a property of a block's elements (read from the objects)."""
        if self._made is not None:
            return list(map(attrgetter(attribute), map(self._made.__getitem__, positions)))
        found: list = [None] * len(positions)
        (places, objects), blocks = self._where(positions)
        for k, value in zip(places, map(attrgetter(attribute), objects)):
            found[k] = value
        for rows, places, local in blocks:
            if attribute in ("n_pos", "n_neg"):
                values = map(self._spelling.__getitem__, map(getattr(rows, attribute).__getitem__, local))
            elif attribute == "name":
                values = map(rows.names.__getitem__, local)
            else:
                letters = list(map(itemgetter(0), map(rows.names.__getitem__, local)))
                readings = {letter: _reading(letter, attribute) for letter in set(letters)}
                if None in readings.values():  # (a property of the objects)
                    return None
                if all(reading is _VALUE for reading in readings.values()):
                    values = map(rows.values.__getitem__, local)
                else:
                    taken = [readings[letter] for letter in letters]
                    values = [rows.values[k] if r is _VALUE else r[0] for k, r in zip(local, taken)]
            for k, value in zip(places, values):
                found[k] = value
        return found

    def _numbering(self, nodes: tuple[str, ...], ground: str) -> tuple[dict[str, int], dict[int, tuple]]:
        """Node spelling -> its index in ``nodes`` (``ground`` -1), and each block's n_pos and n_neg as those indices.

        Made once for a node tuple (call with the lock held): the topology
        check and the MNA assembly both number the blocks' nodes, and each
        node word is looked up once, not once a question.

        Raises
        ------
        KeyError
            When a node is not in ``nodes``.
        """
        import numpy as np

        found = self._numbers
        if found is not None and found[0] is nodes and found[1] == ground:
            return found[2], found[3]
        index = dict(zip(nodes, range(len(nodes))))
        index[ground] = -1
        word = dict(zip(self._spelling, map(index.__getitem__, self._spelling.values())))
        ends = {
            id(block): tuple(
                np.fromiter(
                    map(word.__getitem__, getattr(block.rows, end)[block.start : block.stop]), np.int64, len(block)
                )
                for end in ("n_pos", "n_neg")
            )  # fmt: skip
            for _, block in self._blocks
        }
        self._numbers = (nodes, ground, index, ends, {})
        return index, ends

    def node_numbers(self, positions: list[int], end: str, nodes: tuple[str, ...], ground: str):
        """The index in ``nodes`` (``ground``: -1) of node ``end`` (``"n_pos"`` or ``"n_neg"``) of each element at
        ``positions`` (ascending), as an int64 array; a block's rows read from `_numbering`.

        Raises
        ------
        KeyError
            When a node is not in ``nodes``.
        """
        import numpy as np

        with self._lock:
            index, ends = self._numbering(nodes, ground)
            if self._made is not None:
                names = map(attrgetter(end), map(self._made.__getitem__, positions))
                return np.fromiter(map(index.__getitem__, names), np.int64, len(positions))
            which = ("n_pos", "n_neg").index(end)
            found = np.empty(len(positions), np.int64)
            (places, objects), blocks = self._where(positions)
            found[places] = np.fromiter(map(index.__getitem__, map(attrgetter(end), objects)), np.int64, len(places))
            for rows, places, local in blocks:
                found[places] = self._row_ends(rows)[which][local]
            return found

    def _row_ends(self, rows) -> tuple:
        """The blocks' ends of `_numbering` as two arrays over table ``rows`` (-2 where no block reads), made once."""
        import numpy as np

        ends, made = self._numbers[3], self._numbers[4]
        if id(rows) not in made:
            count = len(rows.names)
            found = made[id(rows)] = (np.full(count, -2, np.int64), np.full(count, -2, np.int64))
            for _, block in self._blocks:
                if block.rows is rows:
                    for whole, part in zip(found, ends[id(block)]):
                        whole[block.start : block.stop] = part
        return made[id(rows)]

    def numbered_branches(self, nodes: tuple[str, ...], ground: str, single: dict[type, str]):
        """Every branch as `netc.netlist.branch_columns.branch_columns` gives it, its nodes as indices in ``nodes``.

        The objects' branches are read in one pass and the blocks' in
        another, then merged into netlist order: a netlist whose plain cards
        alternate with devices has as many blocks as devices. The blocks'
        nodes come from `_numbering`, which the MNA assembly reads too.

        Returns
        -------
        (index, roles, a, b) : lists of the element indices and the roles,
            and the indices of the nodes in ``nodes`` (``ground``: -1) as int64 arrays

        Raises
        ------
        KeyError
            When a node is not in ``nodes``.
        """
        import numpy as np

        index, pos, neg, roles = branch_columns(self._objects, single)  # (index: among the objects)
        with self._lock:
            number, ends = self._numbering(nodes, ground)
        a, b = (np.fromiter(map(number.__getitem__, nodes), np.int64, len(nodes)) for nodes in (pos, neg))
        if not self._blocks:
            return index, roles, a, b
        blocks = [block for _, block in self._blocks]
        sizes = np.fromiter(map(len, blocks), np.int64, len(blocks))
        before = np.concatenate(([0], np.cumsum(sizes)))  # the blocks' cards before each block
        at = np.fromiter(map(itemgetter(0), self._blocks), np.int64, len(blocks))
        shift = before[np.searchsorted(at, np.arange(len(self._objects)), side="right")]
        place = np.concatenate((np.repeat(at, sizes) + np.arange(before[-1]), (np.asarray(index, np.int64) +
                                shift[index]) if index else np.zeros(0, np.int64)))  # fmt: skip
        order = np.argsort(place, kind="stable")
        a, b = (np.concatenate([*(ends[id(block)][end] for block in blocks), whole])[order]
                for end, whole in ((0, a), (1, b)))  # fmt: skip
        names = chain.from_iterable(block.rows.names[block.start : block.stop] for block in blocks)
        roles = [*map(_BLOCK_ROLES.__getitem__, map(itemgetter(0), names)), *roles]
        return place[order].tolist(), list(map(roles.__getitem__, order.tolist())), a, b


class Selection(Sequence):
    """The elements of an `Elements` at some positions (ascending), fields read as columns, objects made if iterated."""

    __slots__ = ("_store", "_positions")

    def __init__(self, store: Elements, positions: list[int]):
        self._store, self._positions = store, positions

    def __len__(self) -> int:
        return len(self._positions)

    def __getitem__(self, index):
        if type(index) is slice:
            return self._store.at(self._positions[index])
        return self._store.at([self._positions[index]])[0]

    def __iter__(self):
        return iter(self._store.at(self._positions))

    def column(self, attribute: str) -> list:
        """``attribute`` of each element, in order (`Elements.column`)."""
        return self._store.column(self._positions, attribute)

    def node_numbers(self, end: str, nodes: tuple[str, ...], ground: str):
        """The index in ``nodes`` of node ``end`` (``"n_pos"`` or ``"n_neg"``) of each element (`Elements.node_numbers`)."""
        return self._store.node_numbers(self._positions, end, nodes, ground)


def classes_of(elements) -> set[type]:
    """The classes of ``elements`` (a sequence of elements, or an `Elements` without making its objects)."""
    return elements.classes() if type(elements) is Elements else set(map(type, elements))


def positions_of(elements) -> dict[type, list[int]]:
    """Each element class (in the order the classes first appear) -> the positions of its elements in ``elements``.

    ``elements`` is a sequence of elements or an `Elements` (whose objects
    it does not make). The classes are numbered once, and each class's
    positions found with numpy, rather than a look-up and an append per element.
    """
    import numpy as np

    types = elements.types() if type(elements) is Elements else list(map(type, elements))
    classes = dict.fromkeys(types)
    if len(classes) <= 1:
        return {cls: list(range(len(types))) for cls in classes}
    number = {cls: k for k, cls in enumerate(classes)}
    codes = np.fromiter(map(number.__getitem__, types), dtype=np.intp, count=len(types))
    return {cls: np.flatnonzero(codes == k).tolist() for cls, k in number.items()}


def selected(elements, positions: list[int]) -> Sequence[Element]:
    """The elements at ``positions`` (ascending): a list, or a `Selection` of an `Elements` with blocks."""
    if type(elements) is Elements:
        if elements._blocks:
            return Selection(elements, positions)
        elements = elements._objects  # (every element an object: the blocks' made, or none)
    return list(map(elements.__getitem__, positions))


def column(elements: Sequence[Element], attribute: str) -> list:
    """``attribute`` of each of ``elements`` (a `Selection` reads it from the columns)."""
    if type(elements) is Selection:
        return elements.column(attribute)
    return list(map(attrgetter(attribute), elements))
