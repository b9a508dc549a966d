"""Semiconductor devices with ngspice 39's equations, evaluated for many instances at once.

This package is the device physics of netc's non-linear circuits, with no
dependency on the netlist or the MNA code. A front end resolves each
``.model`` card (:func:`~netc.compiler.devices.models.resolve_model`), a
device module builds the temperature-adjusted parameters of all instances of
its kind (``build``), and a Newton solver or an MNA linearizer calls, once
per iteration and kind, ``limit`` (ngspice's step limiting, from the previous
iterate) and ``evaluate`` (currents, charges and their exact derivatives),
starting from ``initial`` (ngspice's first guess).

Kinds
-----
``diode``
    Junction diode, ngspice level 1.
``bjt``
    Bipolar transistor, Gummel-Poon as ngspice's level 1 (its equations in
    ``gummel_poon``, its table in ``bjt_parameters``).
``mos1``
    MOSFET level 1, Shichman-Hodges with Meyer's gate capacitances
    (``meyer``; its table and derived defaults in ``mos1_parameters``).
``jfet``
    Junction FET level 1, with the Sydney University doping-tail parameter B.

Conventions
-----------
Branches
    Each kind's ``TOPOLOGY`` names its node roles, its control branches,
    its current branches and its charge branches (:mod:`.evaluation`). A
    branch's voltage is ``v(plus) - v(minus)``; its current flows from
    ``plus`` through the device to ``minus``; its charge sits at ``plus``.
    The current into each terminal (internal nodes included) is
    :func:`~.evaluation.terminal_currents`, and the matrices an MNA stamp
    adds at the instance's nodes are :func:`~.evaluation.node_matrix`.
    Control voltages are passed as an array of shape (N, K), one row per
    instance and one column per control branch.
Signs
    Currents, charges and voltages in an ``Evaluation`` are physical: a
    p-type device's currents have the opposite sign of its n-type twin's.
    ``Evaluation.vectors`` hold ngspice 39's ``.op`` device vectors
    (``@d1[id]``, ...) with ngspice's own signs, documented per kind.
Internal nodes
    A series resistance puts an internal node between a terminal and the
    intrinsic device, named after the instance: ``D1#a`` (diode anode),
    ``Q1#b``, ``Q1#c``, ``Q1#e`` (BJT base, collector, emitter), ``M1#d``,
    ``M1#s`` (MOSFET drain, source), and the addition ``J1#d``, ``J1#s``
    (JFET drain, source). Its role in a topology is ``"#a"``, ``"#b"``, ...;
    the device's ``internal`` masks say which instances have it (a zero
    resistance makes it the terminal itself). The
    series resistances are linear resistors, given as conductances, except
    the BJT's base resistance, which depends on the bias and is one of its
    branches.
States
    Each charge branch with capacitance is a state named after the device:
    ``v_D1`` (a kind with one charge branch) or ``v_<device>.<branch>``:
    ``v_Q1.be``, ``v_Q1.bc``, ``v_Q1.cs``, and the additions ``v_Q1.bx`` (the
    part 1 - XCJC of CJC, outside the base resistance) and ``v_Q1.bs`` (the
    substrate junction of a lateral BJT, at its base); ``v_M1.gs``,
    ``v_M1.gd``, ``v_M1.gb``, ``v_M1.bd``, ``v_M1.bs``; ``v_J1.gs``, ``v_J1.gd``.
Small-signal model
    ``Evaluation.small_signal`` is the linearisation ngspice's ``.ac`` uses:
    the exact Jacobian, except that ngspice stamps the BJT's base resistance
    as the plain conductance ``gx`` at the operating point, and that its
    MOSFET ``gmbs`` for a forward-biased bulk uses the linearised body term.
Scaling and temperature
    Instance AREA scales saturation currents, capacitances and series
    conductances, and the multiplier M (parallel devices) scales everything,
    as ngspice does: GMIN too for the BJT and the JFET, whose ngspice models
    multiply their whole stamp, but not for the diode and the MOSFET. Temperatures are in kelvin inside, degrees
    Celsius on cards (``.temp``, ``TNOM``); ngspice's default temperature
    laws are applied (:mod:`.temperature`), and a temperature coefficient
    netc does not model is an error away from TNOM.
Runaway voltages
    Where a junction's exponential overflows (some 18 V forward) the results
    are inf or nan, without warnings, as ngspice's would be; ``limit`` keeps
    Newton iterates away from them.
GMIN
    ngspice's GMIN (default 1e-12 S) across each junction is part of the
    device (the ``gmin`` keyword of ``evaluate``), so netc's currents are
    ngspice's to the last digits; gmin stepping varies it.
"""

from .evaluation import Branch, Evaluation, Topology, node_matrix, terminal_currents
from .models import MODEL_TYPES, ModelType, resolve_model
from .parameters import Issue, ModelParameters, Parameter, ParameterTable, Support

__all__ = [
    "Branch",
    "Evaluation",
    "Topology",
    "node_matrix",
    "terminal_currents",
    "MODEL_TYPES",
    "ModelType",
    "resolve_model",
    "Issue",
    "ModelParameters",
    "Parameter",
    "ParameterTable",
    "Support",
]
