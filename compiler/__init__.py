"""Compiler: Circuit -> models (MNA descriptor, state space, transfer and impedance functions).

The MNA unknowns are the non-ground node voltages, then the currents of
inductors, voltage sources, E, H and op-amp outputs, in netlist order. The
state-space model's states are the independent capacitor voltages and
inductor currents in netlist order (see ``compile_model``). A caller that
asks several questions of one circuit holds its ``Compilation`` and passes
it instead of the circuit, so the circuit is reduced once.
"""

from netc.compiler.lti.model import Elimination, StateSpace
from netc.compiler.lti.transfer import TransferFunction, TransferFunctions
from netc.compiler.mna.assemble import build_descriptor
from netc.compiler.mna.descriptor import Descriptor
from netc.compiler.mna.outputs import all_signals, resolve_outputs

from .circuit_ode import circuit_ode
from .compilation import CircuitModel, Compilation, compile_circuit, compile_model
from .compile import DENSE_LIMIT, is_small, reduce_circuit
from .functions import admittance, impedance, transfer_functions, transfer_impedance

__all__ = [
    "DENSE_LIMIT",
    "Compilation",
    "CircuitModel",
    "compile_circuit",
    "compile_model",
    "circuit_ode",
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
