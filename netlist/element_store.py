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
"""

from __future__ import annotations

import threading
from collections.abc import Sequence
from itertools import chain
from operator import itemgetter

from .branch_columns import branch_columns
from .bulk import BULK_KINDS, PlainBlock, block_objects
from .collector import collector_paused
from .elements import Element
from .kinds import KIND_NAMED
from .records import ELEMENT_KINDS

__all__ = ["Elements", "classes_of"]


def _plain_role(kind: str) -> str:
    """The role of the one branch n+ -> n- of a plain card of ``kind``: every field but its value at its default."""
    cls = ELEMENT_KINDS[kind]
    ((pos, neg, role),) = KIND_NAMED[kind].branches_of(cls("x", "a", "b", **{cls.value_field: 1.0}))
    assert (pos, neg) == ("a", "b")
    return role


#: first letter of a plain card -> the role of its element's branch
_BLOCK_ROLES = {letter: _plain_role(kind) for letter, kind in BULK_KINDS.items()}


class Elements(Sequence):
    """The elements of a flattened circuit: objects, and blocks of plain cards as columns in their places.

    Parameters
    ----------
    objects : the elements made one by one, in netlist order
    blocks : each block with the number of ``objects`` that come before it, in order
    spelling : node word as written -> the circuit's spelling; holds every node word of the blocks
    """

    __slots__ = ("_objects", "_blocks", "_spelling", "_made", "_lock", "_classes")

    def __init__(self, objects: list[Element], blocks: list[tuple[int, PlainBlock]], spelling: dict[str, str]):
        self._objects, self._blocks, self._spelling = objects, blocks, spelling
        self._made: tuple[Element, ...] | None = None
        self._classes: set[type] | None = None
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
                self._made = tuple(made)
                self._objects, self._blocks, self._spelling = self._made, [], {}
            return self._made

    def __len__(self) -> int:
        return len(self._objects) + sum(len(block) for _, block in self._blocks)

    def __getitem__(self, index):
        if self._made is None and type(index) is int and index >= 0:  # (an element made one by one is at hand)
            for offset, part in self._segments():
                if index < offset + len(part):
                    if type(part) is not PlainBlock:
                        return part[index - offset]
                    break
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

    def numbered_branches(self, number: dict[str, int], single: dict[type, str]):
        """Every branch as `netc.netlist.branch_columns.branch_columns` gives it, with the numbers of its nodes.

        The objects' branches are read in one pass and the blocks' in
        another, then merged into netlist order: a netlist whose plain cards
        alternate with devices has as many blocks as devices.

        Returns
        -------
        (index, pos, neg, roles, a, b) : lists of the element indices, the
            nodes in the circuit's spelling and the roles, and ``number`` of
            the nodes as int64 arrays

        Raises
        ------
        KeyError
            When ``number`` lacks a node.
        """
        import numpy as np

        index, pos, neg, roles = branch_columns(self._objects, single)  # (index: among the objects)
        a, b = (np.fromiter(map(number.__getitem__, nodes), np.int64, len(nodes)) for nodes in (pos, neg))
        if not self._blocks:
            return index, pos, neg, roles, a, b
        spelled, blocks = self._spelling, [block for _, block in self._blocks]
        sizes = np.fromiter(map(len, blocks), np.int64, len(blocks))
        before = np.concatenate(([0], np.cumsum(sizes)))  # the blocks' cards before each block
        at = np.fromiter(map(itemgetter(0), self._blocks), np.int64, len(blocks))
        shift = before[np.searchsorted(at, np.arange(len(self._objects)), side="right")]
        place = np.concatenate((np.repeat(at, sizes) + np.arange(before[-1]), (np.asarray(index, np.int64) +
                                shift[index]) if index else np.zeros(0, np.int64)))  # fmt: skip

        def column(name: str):
            return chain.from_iterable(getattr(block.rows, name)[block.start : block.stop] for block in blocks)

        order = np.argsort(place, kind="stable")
        merged = order.tolist()
        spelt = [list(map(spelled.__getitem__, column(end))) for end in ("n_pos", "n_neg")]
        a, b = (np.concatenate((np.fromiter(map(number.__getitem__, nodes), np.int64, len(nodes)), whole))[order]
                for nodes, whole in zip(spelt, (a, b)))  # fmt: skip
        pos, neg = ([*nodes, *whole] for nodes, whole in zip(spelt, (pos, neg)))
        roles = [*map(_BLOCK_ROLES.__getitem__, map(itemgetter(0), column("names"))), *roles]
        return place[order].tolist(), *(list(map(whole.__getitem__, merged)) for whole in (pos, neg, roles)), a, b


def classes_of(elements) -> set[type]:
    """The classes of ``elements`` (a sequence of elements, or an `Elements` without making its objects)."""
    return elements.classes() if type(elements) is Elements else set(map(type, elements))
