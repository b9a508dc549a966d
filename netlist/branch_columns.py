"""The branches of a big circuit as columns (element index, node, node, role), read with C-level maps."""

from __future__ import annotations

from operator import attrgetter

from .kinds import KIND_NAMED

__all__ = ["branch_columns"]


def _positions(values: list, value) -> list[int]:
    """The positions of ``value`` in ``values`` (C-level searches: quick when it is rare)."""
    found, at = [], -1
    try:
        while True:
            at = values.index(value, at + 1)
            found.append(at)
    except ValueError:
        return found


class _NoNodes:
    """What stands in for an element of several branches while the others' nodes are read."""

    n_pos = n_neg = None


_NO_NODES = _NoNodes()


def branch_columns(elements, single: dict[type, str]) -> tuple[list[int], list[str], list[str], list[str]]:
    """Every branch of ``elements`` as four columns: its element's index, its nodes and its role, in netlist order.

    ``single`` gives the role of each class that is always one branch
    n+ -> n-; those elements' columns are read by C-level maps, every other
    element's branches one by one from its kind (`netc.netlist.kinds`).
    """
    roles = list(map(single.get, map(type, elements)))
    odd = _positions(roles, None)
    some = list(elements)
    for k in odd:
        some[k] = _NO_NODES  # (its branches are read one by one below)
    pos, neg = list(map(attrgetter("n_pos"), some)), list(map(attrgetter("n_neg"), some))
    index: list[int] = list(range(len(elements)))
    if not odd:
        return index, pos, neg, roles
    columns: tuple[list, ...] = ([], [], [], [])
    done = 0
    for k in [*odd, len(elements)]:
        for column, whole in zip(columns, (index, pos, neg, roles)):
            column.extend(whole[done:k])
        for a, b, role in KIND_NAMED[elements[k].kind].branches_of(elements[k]) if k < len(elements) else ():
            for column, value in zip(columns, (k, a, b, role)):
                column.append(value)
        done = k + 1
    return columns
