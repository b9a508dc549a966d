"""Compiler: Circuit -> models (MNA descriptor, state space, transfer and impedance functions).

The MNA unknowns are the non-ground node voltages, then the currents of
inductors, voltage sources, E, H and op-amp outputs, in netlist order. The
state-space model's states are the independent capacitor voltages and
inductor currents in netlist order (see ``compile_model``). A caller that
asks several questions of one circuit holds its ``Compilation`` and passes
it instead of the circuit, so the circuit is reduced once.

The names below are imported on first use, so that importing one submodule
(``netc.compiler.report``) does not import the whole compiler and its
scipy dependencies. A name imported on first use cannot be a submodule's name
(importing the submodule would replace it): the ODE of a circuit is
``netc.compiler.circuit_ode.circuit_ode``.
"""

from netc.netlist.lazy import lazy_attributes

__all__ = [
    "DENSE_LIMIT",
    "Compilation",
    "CircuitModel",
    "compile_circuit",
    "compile_model",
    "is_small",
    "reduce_circuit",
    "Descriptor",
    "admittance",
    "impedance",
    "transfer_functions",
    "transfer_impedance",
    "TransferFunction",
    "TransferFunctions",
    "build_descriptor",
    "Elimination",
    "StateSpace",
    "all_signals",
    "resolve_outputs",
]

_LAZY = {
    "Elimination": ("netc.compiler.lti.model", "Elimination"),
    "StateSpace": ("netc.compiler.lti.model", "StateSpace"),
    "TransferFunction": ("netc.compiler.lti.transfer", "TransferFunction"),
    "TransferFunctions": ("netc.compiler.lti.transfer", "TransferFunctions"),
    "build_descriptor": ("netc.compiler.mna.assemble", "build_descriptor"),
    "Descriptor": ("netc.compiler.mna.descriptor", "Descriptor"),
    "all_signals": ("netc.compiler.mna.outputs", "all_signals"),
    "resolve_outputs": ("netc.compiler.mna.outputs", "resolve_outputs"),
    "CircuitModel": ("netc.compiler.compilation", "CircuitModel"),
    "Compilation": ("netc.compiler.compilation", "Compilation"),
    "compile_circuit": ("netc.compiler.compilation", "compile_circuit"),
    "compile_model": ("netc.compiler.compilation", "compile_model"),
    "DENSE_LIMIT": ("netc.compiler.compile", "DENSE_LIMIT"),
    "is_small": ("netc.compiler.compile", "is_small"),
    "reduce_circuit": ("netc.compiler.compile", "reduce_circuit"),
    "admittance": ("netc.compiler.functions", "admittance"),
    "impedance": ("netc.compiler.functions", "impedance"),
    "transfer_functions": ("netc.compiler.functions", "transfer_functions"),
    "transfer_impedance": ("netc.compiler.functions", "transfer_impedance"),
}

__getattr__ = lazy_attributes("netc.compiler", _LAZY)
