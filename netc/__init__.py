"""netc: compile SPICE netlists of linear circuits into models.

    >>> import netc
    >>> ckt = netc.parse('''rc low-pass
    ... V1 1 0 AC 1
    ... R1 1 2 1k
    ... C1 2 0 1u
    ... ''')
    >>> model = netc.compile(ckt, outputs=["v(2)"])
    >>> model.states, model.A
    (('v_C1',), array([[-1000.]]))

Conventions, stated once for the whole package (DESIGN.md has the full
contract): SPICE (ngspice) semantics; ground is node ``0``; ``i(X)`` flows
from X's first node through X to its second; AC phase in degrees; states
are capacitor voltages ``v_C1`` = v(n+) - v(n-) and inductor currents
``i_L1`` in netlist order; inputs are the independent sources in netlist
order; polynomials are in descending powers of s with monic denominators.
"""

from netc.netlist.diagnostics import CircuitError, Diagnostic, LimitError, NetcError, NetlistError, Span
from netc.netlist.lazy import lazy_attributes
from netc.netlist.limits import Limits

from . import api, course_api, realize_api, reduce_api, responses_api  # noqa: F401 - the submodules, as attributes of the package
from .analyses_api import dc_transfers, noise, pole_sensitivity, sensitivity, transfer_defaults
from .api import (
    ac,
    admittance,
    compilation,
    compile,
    descriptor,
    impedance,
    load,
    operating_point,
    parse,
    read_sweep,
    transfer_functions,
    transfer_impedance,
)
from .arguments import ArgumentError
from .course_api import ac_response_functions, frequency_metrics, step_metrics, thevenin, twoport
from .linearize_api import linearize
from .measure_api import measure
from .realize_api import controllability, kalman, observability, ode, realize, similarity
from .reduce_api import reduce
from .responses_api import decompose, discretize, discretize_transfer, impulse_response, step_response
from .sweeps_api import ac_steps, dc_sweep, deck, monte_carlo, sweep_warnings
from .symbolic_api import closed_form, symbolic_impedance, symbolic_model, symbolic_ode, symbolic_transfer_functions
from .transient_api import transient
from .warning import NetcWarning

__version__ = "0.1.0"

__all__ = [
    "__version__",
    "load",
    "parse",
    "compilation",
    "compile",
    "descriptor",
    "transfer_functions",
    "impedance",
    "admittance",
    "transfer_impedance",
    "operating_point",
    "linearize",
    "ac",
    "read_sweep",
    "transient",
    "noise",
    "transfer_defaults",
    "dc_transfers",
    "pole_sensitivity",
    "sensitivity",
    "dc_sweep",
    "deck",
    "sweep_warnings",
    "ac_steps",
    "measure",
    "monte_carlo",
    "step_response",
    "impulse_response",
    "decompose",
    "discretize",
    "discretize_transfer",
    "twoport",
    "thevenin",
    "step_metrics",
    "frequency_metrics",
    "ac_response_functions",
    "ode",
    "realize",
    "similarity",
    "controllability",
    "observability",
    "kalman",
    "reduce",
    "symbolic_transfer_functions",
    "symbolic_impedance",
    "symbolic_model",
    "symbolic_ode",
    "closed_form",
    "NetcError",
    "NetlistError",
    "LimitError",
    "CircuitError",
    "Diagnostic",
    "Span",
    "Limits",
    "NetcWarning",
    "ArgumentError",
    "StateSpace",
    "TransferFunction",
    "TransferFunctions",
    "Compilation",
]

_LAZY = {
    "StateSpace": ("netc.compiler.lti.model", "StateSpace"),
    "TransferFunction": ("netc.compiler.lti.transfer", "TransferFunction"),
    "TransferFunctions": ("netc.compiler.lti.transfer", "TransferFunctions"),
    "Compilation": ("netc.compiler.compilation", "Compilation"),
    "NotSimilarError": ("netc.compiler.lti.similarity", "NotSimilarError"),
}


__getattr__ = lazy_attributes("netc", _LAZY)
