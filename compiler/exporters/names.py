"""How netc's signal names are spelled for tools that refuse some characters.

python-control forbids ``.`` in signal names (it reserves it for
``system.signal``); netc writes every ``.`` of a hierarchical name as ``:``
there, so ``v_X1.C1`` becomes ``v_X1:C1`` and ``v(X1.n2)`` becomes
``v(X1:n2)``. The mapping is the same for states, inputs and outputs, and
is undone by ``from_control_name``.
"""

from __future__ import annotations

__all__ = ["control_name", "from_control_name"]


def control_name(name: str) -> str:
    """The python-control spelling of a netc name."""
    return name.replace(".", ":")


def from_control_name(name: str) -> str:
    """The netc name behind a python-control spelling."""
    return name.replace(":", ".")
