"""Loading the front end's lark grammars, with their LALR tables cached beside the package.

Building LALR tables takes a good part of a second per grammar, paid by every
``netc`` process, so lark keeps them in ``__pycache__`` beside this module, as
Python keeps bytecode (lark checks each grammar's hash and rebuilds a stale
file). Not in the shared temporary folder, where another user could plant the
pickle lark would load.
"""

from __future__ import annotations

import os

from lark import Lark

__all__ = ["load_grammar"]


def load_grammar(name: str, *, propagate_positions: bool = True) -> Lark:
    """The LALR parser of ``netlist/NAME`` (e.g. ``"spice.lark"``), from the cache when it is fresh."""
    return Lark.open(name, rel_to=__file__, parser="lalr", propagate_positions=propagate_positions,
                     cache=_cache_file(name))  # fmt: skip


def _cache_file(name: str) -> str | bool:
    folder = os.path.join(os.path.dirname(os.path.abspath(__file__)), "__pycache__")
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError:
        return False
    return os.path.join(folder, f"{name}.cache")
