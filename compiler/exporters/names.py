"""How netc's signal and element names are spelled for tools that refuse some characters.

netc names states ``v_C1``, ``i_L1`` and, inside subcircuit instance X1,
``v_X1.C1``; inputs by source (``V1``, ``X1.I2``); outputs by signal
(``v(2)``, ``v(a,b)``, ``i(X1.R1)``). Each exporter keeps these names where
its target accepts them and maps them here otherwise, the same way every
time:

=============  ==============================================================
target         spelling
=============  ==============================================================
json, npz,     unchanged
mat, csv
MATLAB ``.m``  unchanged inside ``'...'`` char literals (a ``'`` is doubled);
               MATLAB's ``ss`` accepts any name
python-        signals: every ``.`` is written ``:`` (python-control reserves
control        ``.`` for ``system.signal``): ``v_X1.C1`` -> ``v_X1:C1``;
               undone by :func:`from_control_name`. The system's name (a
               model's title, ``v(3)/V1`` for a transfer function):
               :func:`control_system_name`, every ``.`` written ``․``
               (U+2024 ONE DOT LEADER, which reads the same), so
               ``Q = 0.707`` stays ``Q = 0․707``
Modelica       :func:`modelica_identifier`: each run of characters other than
               letters, digits and ``_`` becomes one ``_``, trailing ``_``
               dropped, ``_`` put before a leading digit and after a reserved
               word: ``v(a,b)`` -> ``v_a_b``, ``v_X1.C1`` -> ``v_X1_C1``;
               :func:`modelica_identifiers` adds ``_2``, ``_3``... to names
               that would collide, in order
SPICE          :func:`spice_element_name`: an element whose flattened name
               does not start with its kind letter gets the letter and a
               ``.`` in front, ngspice's own spelling of a flattened instance:
               ``X1.R1`` -> ``R.X1.R1``; node names are unchanged. States read
               the spelling back (:func:`unflattened_name`), so that the
               export's states are the original's: ``v_X1.C1``
LaTeX          typeset, not mapped (``netc.compiler.exporters.latex``): ``v_C1``
               -> ``v_{C1}``
=============  ==============================================================
"""

from __future__ import annotations

import re
from collections.abc import Iterable

__all__ = [
    "control_name",
    "control_system_name",
    "from_control_name",
    "matlab_string",
    "modelica_identifier",
    "modelica_identifiers",
    "spice_element_name",
    "unflattened_name",
]

_MODELICA_INVALID = re.compile(r"[^A-Za-z0-9_]+")

# Modelica 3.6 reserved words (section 2.3.3), which may not be identifiers
_MODELICA_KEYWORDS = frozenset(
    """
    algorithm and annotation block break class connect connector constant constrainedby der
    discrete each else elseif elsewhen encapsulated end enumeration equation expandable extends
    external false final flow for function if import impure in initial inner input loop model not
    operator or outer output package parameter partial protected public pure record redeclare
    replaceable return stream then true type when while within
    """.split()
)


def control_name(name: str) -> str:
    """The python-control spelling of a netc name."""
    return name.replace(".", ":")


#: what a system name's ``.`` is written as for python-control: U+2024 ONE DOT LEADER, which reads as a full stop
_DOT_LEADER = "\u2024"


def control_system_name(name: str) -> str:
    """The python-control name of a system called ``name`` (a title): each ``.`` as U+2024, which reads the same.

    >>> control_system_name("Q = 0.707") == "Q = 0\u2024707"
    True
    """
    return name.replace(".", _DOT_LEADER)


def from_control_name(name: str) -> str:
    """The netc name behind a python-control spelling (of a signal or of a system)."""
    return name.replace(":", ".").replace(_DOT_LEADER, ".")


def matlab_string(name: str) -> str:
    """``name`` as a MATLAB char literal, quotes included: ``v(out)`` -> ``'v(out)'``."""
    return "'" + name.replace("'", "''") + "'"


def modelica_identifier(name: str) -> str:
    """A valid Modelica identifier for ``name``: ``v(a,b)`` -> ``v_a_b``, ``i(X1.R1)`` -> ``i_X1_R1``."""
    identifier = _MODELICA_INVALID.sub("_", name).rstrip("_") or "_"
    if identifier[0].isdigit():
        identifier = "_" + identifier
    if identifier in _MODELICA_KEYWORDS:
        identifier += "_"
    return identifier


def modelica_identifiers(names: Iterable[str], *, taken: Iterable[str] = ()) -> list[str]:
    """:func:`modelica_identifier` of each name, made unique in order with ``_2``, ``_3``...

    ``taken`` holds identifiers already in use (compared as Modelica does,
    case-sensitively).
    """
    used = set(taken)
    identifiers = []
    for name in names:
        base = identifier = modelica_identifier(name)
        count = 1
        while identifier in used:
            count += 1
            identifier = f"{base}_{count}"
        used.add(identifier)
        identifiers.append(identifier)
    return identifiers


def spice_element_name(name: str, letter: str) -> str:
    """The SPICE name of element ``name`` whose card starts with ``letter``: ``X1.R1`` -> ``R.X1.R1``."""
    return name if name[:1].upper() == letter.upper() else f"{letter.upper()}.{name}"


def unflattened_name(name: str, letter: str) -> str:
    """The hierarchical name that ngspice's spelling of a flattened element stands for: ``C.X1.C1`` -> ``X1.C1``.

    The inverse of :func:`spice_element_name` for the names it prefixes: a
    card ``letter.path`` whose ``path`` is itself hierarchical (an instance's
    ``X1.C1``, a LAPLACE source's ``E1.x1``). Other names are unchanged
    (``C1``, ``C.1``, ``Cx.y``).

    >>> unflattened_name("C.E1.x1", "C"), unflattened_name("C.1", "C"), unflattened_name("L.X1.L1", "C")
    ('E1.x1', 'C.1', 'L.X1.L1')
    """
    head, _, path = name.partition(".")
    return path if head.upper() == letter.upper() and "." in path else name
