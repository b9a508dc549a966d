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

import importlib

from netc.netlist.diagnostics import CircuitError, Diagnostic, LimitError, NetcError, NetlistError, Span
from netc.netlist.lazy import lazy_attributes
from netc.netlist.limits import Limits

from .arguments import ArgumentError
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

#: the public functions and classes, imported on first use: ``import netc`` (and so every ``netc`` command,
#: ``--help`` included) reads no netlist module, numpy or scipy until a name that needs them is asked for
_LAZY = {
    "dc_transfers": ("netc.analyses_api", "dc_transfers"),
    "noise": ("netc.analyses_api", "noise"),
    "pole_sensitivity": ("netc.analyses_api", "pole_sensitivity"),
    "sensitivity": ("netc.analyses_api", "sensitivity"),
    "transfer_defaults": ("netc.analyses_api", "transfer_defaults"),
    "ac": ("netc.api", "ac"),
    "admittance": ("netc.api", "admittance"),
    "compilation": ("netc.api", "compilation"),
    "compile": ("netc.api", "compile"),
    "descriptor": ("netc.api", "descriptor"),
    "impedance": ("netc.api", "impedance"),
    "load": ("netc.api", "load"),
    "operating_point": ("netc.api", "operating_point"),
    "parse": ("netc.api", "parse"),
    "read_sweep": ("netc.api", "read_sweep"),
    "transfer_functions": ("netc.api", "transfer_functions"),
    "transfer_impedance": ("netc.api", "transfer_impedance"),
    "ac_response_functions": ("netc.course_api", "ac_response_functions"),
    "frequency_metrics": ("netc.course_api", "frequency_metrics"),
    "step_metrics": ("netc.course_api", "step_metrics"),
    "thevenin": ("netc.course_api", "thevenin"),
    "twoport": ("netc.course_api", "twoport"),
    "linearize": ("netc.linearize_api", "linearize"),
    "measure": ("netc.measure_api", "measure"),
    "controllability": ("netc.realize_api", "controllability"),
    "kalman": ("netc.realize_api", "kalman"),
    "observability": ("netc.realize_api", "observability"),
    "ode": ("netc.realize_api", "ode"),
    "realize": ("netc.realize_api", "realize"),
    "similarity": ("netc.realize_api", "similarity"),
    "reduce": ("netc.reduce_api", "reduce"),
    "decompose": ("netc.responses_api", "decompose"),
    "discretize": ("netc.responses_api", "discretize"),
    "discretize_transfer": ("netc.responses_api", "discretize_transfer"),
    "impulse_response": ("netc.responses_api", "impulse_response"),
    "step_response": ("netc.responses_api", "step_response"),
    "ac_steps": ("netc.sweeps_api", "ac_steps"),
    "dc_sweep": ("netc.sweeps_api", "dc_sweep"),
    "deck": ("netc.sweeps_api", "deck"),
    "monte_carlo": ("netc.sweeps_api", "monte_carlo"),
    "sweep_warnings": ("netc.sweeps_api", "sweep_warnings"),
    "closed_form": ("netc.symbolic_api", "closed_form"),
    "symbolic_impedance": ("netc.symbolic_api", "symbolic_impedance"),
    "symbolic_model": ("netc.symbolic_api", "symbolic_model"),
    "symbolic_ode": ("netc.symbolic_api", "symbolic_ode"),
    "symbolic_transfer_functions": ("netc.symbolic_api", "symbolic_transfer_functions"),
    "transient": ("netc.transient_api", "transient"),
    "StateSpace": ("netc.compiler.lti.model", "StateSpace"),
    "TransferFunction": ("netc.compiler.lti.transfer", "TransferFunction"),
    "TransferFunctions": ("netc.compiler.lti.transfer", "TransferFunctions"),
    "Compilation": ("netc.compiler.compilation", "Compilation"),
    "NotSimilarError": ("netc.compiler.lti.similarity", "NotSimilarError"),
}
#: the API's modules, as attributes of the package (``netc.realize_api.ode``), imported on first use too
_SUBMODULES = frozenset({"api", "course_api", "realize_api", "reduce_api", "responses_api"})


_public = lazy_attributes("netc", _LAZY)


def __getattr__(name: str):
    if name in _SUBMODULES:
        return importlib.import_module(f"netc.{name}")
    return _public(name)


def __dir__() -> list[str]:
    """The names imported on first use too, so that ``dir(netc)`` and an interpreter's completion list them."""
    return sorted(set(globals()) | set(__all__) | _SUBMODULES)
