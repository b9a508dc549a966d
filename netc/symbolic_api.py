"""The symbolic answers of ``import netc`` (``pip install 'netc[symbolic]'``): each is one call into ``compiler.symbolic``.

Results are SymPy objects in the element symbols: by default every R, L,
C, K, controlled-source gain and finite op-amp gain stays a symbol named
after its element, and a value written as an expression of ``.param``
parameters (``R1 1 2 {R}``, ``C1 2 0 {tau/R}``) stays that expression of
the independent parameters it reads, so ``.param R=1k C=1u`` gives ``R``
and ``C``, not ``R1`` and ``C1`` (``symbols=`` lists the elements and
parameters to keep; every other value is an exact number). ``ideal_limit=True`` takes every finite op-amp gain to
infinity first (the op-amp becomes the nullor it tends to). Every result is
checked against the numeric model of the same circuit before it is
returned. python-flint is imported when one of these functions runs; SymPy only
when SymPy objects are asked for (``.expr``, ``.num``, ``.den``), or by the
results that are SymPy throughout (state space, ODE, closed forms).
"""

from __future__ import annotations

from collections.abc import Sequence

from netc.netlist.circuit import Circuit

from .located import located

__all__ = [
    "symbolic_transfer_functions",
    "symbolic_impedance",
    "symbolic_model",
    "symbolic_ode",
    "closed_form",
    "ideal_limit",
]


def ideal_limit(circuit: Circuit, symbols: Sequence[str] | None = None) -> Circuit:
    """``circuit`` with every finite-gain op-amp made ideal (A0 -> infinity: a nullor).

    ``symbols`` (when given) must not name one of those op-amps: its gain is no longer a value.
    """
    from netc.compiler.symbolic.symbols import ideal_opamps

    return ideal_opamps(circuit, symbols)


def _prepared(circuit: Circuit, symbols, limit: bool) -> Circuit:
    return ideal_limit(circuit, symbols) if limit else circuit


@located
def symbolic_transfer_functions(
    circuit: Circuit,
    inputs: Sequence[str] | None = None,
    outputs: Sequence[str] | None = None,
    *,
    symbols: Sequence[str] | None = None,
    ideal_limit: bool = False,
):
    """One ``SymbolicTransfer`` per (input, output) pair, inputs outermost, as ``netc.transfer_functions``.

    Examples
    --------
    >>> import netc
    >>> ckt = netc.parse("rc\\nV1 1 0 AC 1\\nR1 1 2 1k\\nC1 2 0 1u\\n")
    >>> (h,) = netc.symbolic_transfer_functions(ckt, outputs=["v(2)"])
    >>> h.expression, h.symbols
    ('1/(C1*R1*s + 1)', ('R1', 'C1'))
    """
    from netc.compiler.symbolic.transfer import symbolic_transfer_functions as _symbolic

    circuit = _prepared(circuit, symbols, ideal_limit)
    return _symbolic(circuit, inputs=inputs, outputs=outputs, symbols=symbols)


@located
def symbolic_impedance(
    circuit: Circuit,
    node: str,
    node2: str = "0",
    *,
    sense: Sequence[str] | None = None,
    symbols: Sequence[str] | None = None,
    ideal_limit: bool = False,
):
    """Z(s) between ``node`` and ``node2`` (or the transfer impedance to the nodes ``sense``), sources zeroed."""
    from netc.compiler.symbolic.transfer import symbolic_impedance as _symbolic

    circuit = _prepared(circuit, symbols, ideal_limit)
    return _symbolic(circuit, node, node2, sense=None if sense is None else tuple(sense), symbols=symbols)


@located
def symbolic_model(
    circuit: Circuit,
    outputs: Sequence[str] | None = None,
    *,
    symbols: Sequence[str] | None = None,
    ideal_limit: bool = False,
):
    """The state-space model in symbols (``SymbolicModel``): the numeric model's states, A..D as SymPy-able entries.

    Examples
    --------
    >>> import netc
    >>> ckt = netc.parse("rc\\nV1 1 0 AC 1\\nR1 1 2 1k\\nC1 2 0 1u\\n")
    >>> model = netc.symbolic_model(ckt, outputs=["v(2)"])
    >>> model.numeric.states, model.A[0][0].expression
    (('v_C1',), '-1/(C1*R1)')
    """
    from netc.compiler.symbolic.model import symbolic_model as _symbolic

    circuit = _prepared(circuit, symbols, ideal_limit)
    return _symbolic(circuit, outputs, symbols=symbols)


@located
def symbolic_ode(
    circuit: Circuit,
    *,
    input: str | None = None,
    output: str | None = None,
    symbols: Sequence[str] | None = None,
    ideal_limit: bool = False,
):
    """``(equation, ode)``: the numeric ``netc.ode`` equation and its symbolic Q(D) y = P(D) x (``SymbolicODE``)."""
    from netc.compiler.symbolic.ode import symbolic_ode as _symbolic

    circuit = _prepared(circuit, symbols, ideal_limit)
    return _symbolic(circuit, input=input, output=output, symbols=symbols)


@located
def closed_form(
    circuit: Circuit,
    outputs: Sequence[str] | None = None,
    *,
    kind: str = "total",
    source: str | None = None,
    symbols: Sequence[str] | None = (),
    ideal_limit: bool = False,
):
    """The response in time as a SymPy expression in ``t`` per output signal (``ClosedForm``).

    ``kind`` is ``"step"`` or ``"impulse"`` (of ``source``, from rest), ``"zero_input"``
    (from the ``IC=``/``.ic`` state), ``"zero_state"`` (the deck's DC sources switched on
    at t = 0) or ``"total"`` (both: the ``uic`` transient). ``symbols=()`` (the default)
    gives numeric coefficients; names (or None for every value) keep those symbolic,
    where the denominator factors into first- and second-order factors over them.
    """
    from netc.compiler.symbolic.closed_form import closed_form as _closed_form

    circuit = _prepared(circuit, symbols, ideal_limit)
    return _closed_form(circuit, outputs, kind=kind, source=source, symbols=symbols)
