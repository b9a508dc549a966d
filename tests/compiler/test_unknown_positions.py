"""`Unknowns` groups the elements by class in one numpy pass: the same grouping as a plain loop."""

from hypothesis import given
from hypothesis import strategies as st

from netc.netlist.element_store import positions_of as _positions
from netc.netlist.elements import Capacitor, Inductor, Resistor, VoltageSource

_MAKERS = (
    lambda k: Resistor(f"R{k}", "1", "0", 1.0),
    lambda k: Capacitor(f"C{k}", "1", "0", 1.0),
    lambda k: Inductor(f"L{k}", "1", "0", 1.0),
    lambda k: VoltageSource(f"V{k}", "1", "0", dc=1.0),
)


def _loop(elements) -> dict[type, list[int]]:
    groups: dict[type, list[int]] = {}
    for position, element in enumerate(elements):
        groups.setdefault(type(element), []).append(position)
    return groups


@given(st.lists(st.integers(0, len(_MAKERS) - 1), max_size=40))
def test_positions_group_like_a_loop_in_order_of_first_appearance(choices):
    elements = [_MAKERS[choice](k) for k, choice in enumerate(choices)]
    found = _positions(elements)
    expected = _loop(elements)
    assert list(found) == list(expected)  # the classes in the order they first appear
    assert found == expected
    assert all(type(p) is int for group in found.values() for p in group)
