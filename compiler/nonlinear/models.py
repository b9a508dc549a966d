"""The circuit's ``.model`` cards resolved against the device tables, with each issue at its parameter.

Each model a device uses is resolved once per device temperature
(`netc.compiler.devices.resolve_model`: parameters validated, ngspice's
derived defaults applied). What the tables say about a parameter becomes a
positioned diagnostic at that parameter on the ``.model`` card: a warning for
one ngspice or netc ignores (an unknown name, a noise coefficient), an error
for one whose effect netc does not reproduce (a BSIM ``LEVEL``, a
temperature coefficient away from TNOM). A parameter written as a word
that is not a number (``mfg=NXP``) is ignored with a warning when the table
does not know it, and is an error when it does.
"""

from __future__ import annotations

from netc.compiler.devices import MODEL_TYPES, ModelParameters, resolve_model
from netc.netlist.circuit import Circuit
from netc.netlist.diagnostics import CircuitError, Diagnostic, error, warning
from netc.netlist.models import Model
from netc.netlist.semiconductors import Semiconductor

from .options import Options

__all__ = ["resolve_models"]


def resolve_models(circuit: Circuit, devices: list[Semiconductor], options: Options):
    """The model parameters of every device, and the diagnostics about their cards.

    Returns
    -------
    parameters : list of ModelParameters
        One per device, in the order of ``devices`` (shared between devices
        of one model at one temperature).
    diagnostics : list of Diagnostic
        The warnings, each once per card position and message.

    Raises
    ------
    CircuitError
        With every error about the models in use (and the warnings).
    """
    models = {m.name.lower(): m for m in circuit.models}
    resolved: dict[tuple[str, float], ModelParameters] = {}
    diagnostics: list[Diagnostic] = []
    found = []
    for device in devices:
        model = models[device.model.lower()]
        temperature = device.temperature(options.temp)
        key = (model.name.lower(), temperature)
        if key not in resolved:
            resolved[key] = _resolve(model, temperature, options, diagnostics)
        found.append(resolved[key])
    unique = list(dict.fromkeys(diagnostics))
    if any(d.severity == "error" for d in unique):
        raise CircuitError(*unique)
    return found, unique


def _resolve(model: Model, temperature: float, options: Options, diagnostics: list[Diagnostic]) -> ModelParameters:
    table = MODEL_TYPES[model.type].table
    spans = {p.name.upper(): p.span for p in model.parameters}
    numbers = {}
    for p in model.parameters:
        if isinstance(p.value, str):
            if p.name in table:
                diagnostics.append(error(p.span, f".model {model.name}: {p.name.upper()}={p.value} is not a number",
                                         f"give {table[p.name].name} a value in {table[p.name].unit or 'numbers'}"))  # fmt: skip
            else:
                diagnostics.append(warning(p.span, f".model {model.name}: unknown {table.device} parameter "
                                           f"{p.name.upper()}={p.value} is ignored (as ngspice does)"))  # fmt: skip
            continue
        numbers[p.name] = p.value
    parameters = resolve_model(model.type, numbers, temp=temperature, tnom=options.tnom)
    for issue in parameters.issues:
        span = spans.get(issue.name.upper(), model.span)
        report = error if issue.severity == "error" else warning
        diagnostics.append(report(span, f".model {model.name}: {issue.message}", issue.hint or None))
    return parameters
