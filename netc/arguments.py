"""The arguments of an API call that name parts of a circuit, checked before the call, and the error that names one.

A node, a signal or a source given to ``netc.compile``, ``netc.impedance``
and the rest is not in the netlist: an error about it has no position in
the file, it is about the call. ``check_arguments`` reads the arguments by
their parameter names (``outputs``/``output``: signals; ``inputs``/``input``/
``source``: independent sources; ``node``/``node2``: nodes; ``port1``,
``port2``, ``port_in``, ``port_out``: pairs of nodes) and raises an
`ArgumentError` for the first that names nothing in the circuit, with a
did-you-mean hint. The CLI shows it on the command line:
``netc: --output v(9): there is no node '9'``.
"""

from __future__ import annotations

from collections.abc import Mapping

from netc.netlist.diagnostics import CircuitError, Diagnostic, error

__all__ = ["ArgumentError", "check_arguments"]

_SIGNALS = ("outputs", "output")
_SOURCES = ("inputs", "input", "source")
_NODES = ("node", "node2")
_PORTS = ("port1", "port2", "port_in", "port_out")


class ArgumentError(CircuitError, ValueError):
    """An argument of a call names nothing in the circuit (or is malformed): an error about the call, not the netlist.

    Attributes
    ----------
    argument : the parameter's name (``"outputs"``, ``"node"``...)
    value : the value at fault, as given (one signal of ``outputs``, say)
    """

    def __init__(self, argument: str, value: str, *diagnostics: Diagnostic):
        self.argument = argument
        self.value = value
        super().__init__(*diagnostics)

    @property
    def message(self) -> str:
        """The first diagnostic's message."""
        return self.diagnostics[0].message if self.diagnostics else ""


def _many(value) -> list[str]:
    return [value] if isinstance(value, str) else list(value)


def _sources(circuit) -> list[str]:
    from netc.netlist import elements as el

    return [e.name for e in circuit.elements if isinstance(e, (el.VoltageSource, el.CurrentSource))]


def _check_signal(circuit, argument: str, signal) -> None:
    from netc.compiler import resolve_outputs

    try:
        resolve_outputs(circuit, [signal])
    except CircuitError as exc:
        raise ArgumentError(argument, str(signal), *(d for d in exc.diagnostics if d.severity == "error")) from None


def _check_source(circuit, argument: str, name: str) -> None:
    from netc.netlist.diagnostics import suggestion

    sources = _sources(circuit)
    if str(name).lower() not in {s.lower() for s in sources}:
        hint = suggestion(str(name), sources) if sources else "the circuit has no independent sources"
        raise ArgumentError(
            argument, str(name), error(None, f"{name!r} is not an independent source of the circuit", hint)
        )


def _check_node(circuit, argument: str, name: str) -> None:
    from netc.netlist.diagnostics import suggestion

    try:
        circuit.node(str(name))
    except KeyError:
        raise ArgumentError(
            argument, str(name), error(None, f"there is no node {name!r}", suggestion(str(name), circuit.nodes))
        ) from None


def check_arguments(circuit, arguments: Mapping[str, object]) -> None:
    """Raise `ArgumentError` for the first argument that names a signal, source or node ``circuit`` lacks.

    ``arguments`` maps parameter names to values (None: not given); names
    outside the four groups of the module docstring are not looked at.
    """
    for argument, value in arguments.items():
        if value is None:
            continue
        if argument in _SIGNALS:
            for signal in _many(value):
                _check_signal(circuit, argument, signal)
        elif argument in _SOURCES:
            for name in _many(value):
                _check_source(circuit, argument, name)
        elif argument in _NODES:
            _check_node(circuit, argument, value)
        elif argument in _PORTS:
            for name in _many(value):
                _check_node(circuit, argument, name)
