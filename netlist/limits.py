"""Resource limits that stop hostile input early with a clear error.

The defaults never bother a real circuit; every one can be raised by
passing another ``Limits`` to ``netlist.parse`` / ``netlist.load``.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Limits"]


@dataclass(frozen=True)
class Limits:
    """Bounds on what the front end accepts.

    Attributes
    ----------
    max_file_bytes : size of one netlist or included file
    max_line_length : characters in one physical line
    max_card_length : characters in one logical card (after ``+`` continuations)
    max_expression_length : characters in one expression
    max_expression_depth : nesting of parentheses and operators in one expression
    max_include_depth : nesting of ``.include`` / ``.lib``
    max_subckt_depth : nesting of subcircuit instances
    max_elements : elements after every subcircuit is expanded
    max_param_depth : chain of parameters that refer to parameters
    """

    max_file_bytes: int = 64 * 2**20
    max_line_length: int = 100_000
    max_card_length: int = 1_000_000
    max_expression_length: int = 10_000
    max_expression_depth: int = 100
    max_include_depth: int = 32
    max_subckt_depth: int = 64
    max_elements: int = 5_000_000
    max_param_depth: int = 100
