"""Compiler: Circuit -> models (MNA descriptor, state space, transfer and impedance functions).

The MNA unknowns are the non-ground node voltages, then the currents of
inductors, voltage sources, E, H and op-amp outputs, in netlist order. The
state-space model's states are the independent capacitor voltages and
inductor currents in netlist order (see ``compile_model``).
"""

from netc.compiler.lti.model import Elimination, StateSpace
from netc.compiler.lti.transfer import TransferFunction
from netc.compiler.mna.assemble import build_descriptor
from netc.compiler.mna.descriptor import Descriptor
from netc.compiler.mna.outputs import all_signals, resolve_outputs

from .compile import DENSE_LIMIT, compile_model, is_small, reduce_circuit
from .functions import admittance, impedance, transfer_functions, transfer_impedance

__all__ = [
    "DENSE_LIMIT",
    "compile_model",
    "is_small",
    "reduce_circuit",
    "Descriptor",
    "admittance",
    "impedance",
    "transfer_functions",
    "transfer_impedance",
    "TransferFunction",
    "build_descriptor",
    "Elimination",
    "StateSpace",
    "all_signals",
    "resolve_outputs",
]
