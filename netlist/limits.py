"""Resource limits that stop hostile input early with a clear error.

The defaults never bother a real circuit; every one can be raised by
passing another ``Limits`` to ``netlist.parse`` / ``netlist.load``, e.g.
``netc.load(path, limits=netc.Limits(max_elements=20_000_000))``. Each limit
is checked before the work it bounds is done, and its error names the card
where it was exceeded.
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
    max_total_bytes : size of the netlist and every file it includes, added up
        (a file included twice counts twice; characters as decoded)
    max_includes : files spliced in by ``.include`` / ``.lib``, repeats counted
    max_include_depth : nesting of ``.include`` / ``.lib``
    max_line_length : characters in one physical line, the title line included
    max_card_length : characters in one logical card (after ``+`` continuations)
    max_expression_length : characters in one expression
    max_expression_depth : nesting in one expression: parentheses, function
        calls, and operators that apply to the result of another operator
        (a sum of n terms is n - 1 levels deep)
    max_param_depth : chain of parameters that refer to parameters
    max_subckt_depth : nesting of subcircuit instances
    max_elements : elements after every subcircuit is expanded
    max_instances : subcircuit instances after expansion
    max_param_evaluations : parameter values computed while expanding (every
        instance evaluates its subcircuit's parameters once)
    max_points : points of one ``.ac``, ``.dc`` or ``.tran`` analysis
    """

    max_file_bytes: int = 64 * 2**20
    max_total_bytes: int = 256 * 2**20
    max_includes: int = 1000
    max_include_depth: int = 32
    max_line_length: int = 100_000
    max_card_length: int = 1_000_000
    max_expression_length: int = 10_000
    max_expression_depth: int = 1000
    max_param_depth: int = 100
    max_subckt_depth: int = 64
    max_elements: int = 5_000_000
    max_instances: int = 1_000_000
    max_param_evaluations: int = 5_000_000
    max_points: int = 10_000_000
