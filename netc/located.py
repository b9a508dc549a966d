"""How every public function takes its subject and places its errors.

An API function's first argument is a circuit or a held compilation
(``circuit_of`` finds the circuit in either). ``located`` wraps the function:
it checks the names the call gives against the circuit (``netc.ArgumentError``
names the argument), hands a non-linear circuit's small-signal compilation to
the linear functions, and places an error about the whole circuit at the
netlist's first line. ``issued`` turns a result's warnings into ``NetcWarning``.
"""

from __future__ import annotations

import dataclasses
import functools

from netc.netlist.circuit import Circuit
from netc.netlist.diagnostics import NetcError, Span

__all__ = ["located", "circuit_of", "in_time", "issued"]


def circuit_of(subject) -> Circuit | None:
    """The circuit of a circuit, a held compilation or a circuit's model; None for anything else."""
    if isinstance(subject, Circuit):
        return subject
    from netc.compiler import CircuitModel, Compilation

    return subject.circuit if isinstance(subject, (Compilation, CircuitModel)) else None


def in_time(subject, outputs):
    """``(subject, outputs)`` for a time response: the circuit with every resistor at its DC resistance.

    A compiled model is small-signal (a resistor's ``ac=`` value,
    `netc.netlist.resistors`), but ngspice's transient uses R: a subject with
    such resistors is recompiled from `netc.netlist.resistors.for_dc` of its
    circuit, for its own outputs when none are given. Any other subject, and
    a non-linear circuit's small-signal compilation, is returned as it is.
    """
    from netc.netlist.resistors import for_dc

    circuit = circuit_of(subject)
    if circuit is None or getattr(subject, "linearization", None) is not None:
        return subject, outputs
    dc = for_dc(circuit)
    if dc is circuit:
        return subject, outputs
    return dc, outputs if outputs is not None or isinstance(subject, Circuit) else subject.outputs


def located(function=None, *, linearize: bool = True):
    """Check the arguments that name parts of the circuit, and report every error about the circuit at its first line.

    A circuit with devices or behavioural sources given to a linear function
    (``linearize``, the default) is replaced by the compilation of its
    small-signal circuit at the DC operating point (`netc.linearize`), so
    every linear function works on that model, found once per call; the
    arguments are then checked against the small-signal circuit, whose
    internal nodes (``Q1#b``) are signals too. ``@located(linearize=False)``
    marks the functions that solve the non-linear circuit itself.

    The arguments named ``outputs``, ``inputs``, ``source``, ``node``,
    ``port1`` and the like are checked against the circuit first
    (``netc.arguments.check_arguments``): an error about one is an
    ``ArgumentError``, about the call, without a position in the netlist.
    Most other errors point at the card they are about; the ones about the
    circuit as a whole (no unique solution, an output that needs an input
    derivative) get ``FILE:1:1``, so that every diagnostic carries a
    position. The first argument is a circuit, its compilation or its model
    (anything else, such as a transfer function, has no netlist: its errors
    stay as they are).
    """
    if function is None:
        return functools.partial(located, linearize=linearize)
    from inspect import signature

    parameters = signature(function)
    first = next(iter(parameters.parameters))

    @functools.wraps(function)
    def wrapper(subject, *args, **kwargs):
        circuit = circuit_of(subject)
        if linearize and circuit is not None and isinstance(subject, Circuit):
            subject = _small_signal(subject)
            circuit = circuit_of(subject)
        if circuit is not None:
            from .arguments import check_arguments

            try:
                bound = parameters.bind_partial(subject, *args, **kwargs).arguments
            except TypeError:  # a wrong call: the function itself says so
                bound = {}
            check_arguments(circuit, {name: value for name, value in bound.items() if name != first})
        try:
            return function(subject, *args, **kwargs)
        except NetcError as exc:
            from .arguments import ArgumentError

            if isinstance(exc, ArgumentError) or circuit is None or all(d.span is not None for d in exc.diagnostics):
                raise
            where = Span(circuit.file, 1, 1)
            diagnostics = [d if d.span is not None else dataclasses.replace(d, span=where) for d in exc.diagnostics]
            raise type(exc)(*diagnostics) from None

    return wrapper


def _small_signal(circuit: Circuit):
    """``circuit`` itself when it is linear, else the held compilation of its small-signal circuit (errors located)."""

    if not circuit.nonlinear:
        return circuit
    from .linearize_api import held_linearization

    try:
        return held_linearization(circuit)
    except NetcError as exc:
        where = Span(circuit.file, 1, 1)
        raise type(exc)(
            *(d if d.span is not None else dataclasses.replace(d, span=where) for d in exc.diagnostics)
        ) from None


def issued(result, diagnostics=None):
    """``result``, after its warnings (``result.diagnostics`` unless given) are issued as ``NetcWarning``."""
    from .warning import issue

    issue(result.diagnostics if diagnostics is None else diagnostics)
    return result
