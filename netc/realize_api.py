"""The input-output view of ``import netc``: differential equations, realizations, similarity, Kalman.

A *system* here is a ``Circuit`` or its ``netc.compilation`` (compiled
first, with ``outputs``), a ``StateSpace``, a ``TransferFunction``, or a pair
``(num, den)`` of coefficient sequences in descending powers of s. Each
function is one call into ``netc.compiler`` (``circuit_ode``) or
``netc.compiler.lti`` (``realization``, ``similarity``, ``controllability``,
``kalman``).
"""

from __future__ import annotations

from collections.abc import Sequence

from netc.netlist.circuit import Circuit

from .located import located

__all__ = ["ode", "realize", "similarity", "controllability", "observability", "kalman", "REALIZATIONS"]

#: what ``realize`` builds: the canonical forms, then ``dual`` and ``minimal``
REALIZATIONS = ("controllable", "observable", "modal", "jordan", "dual", "minimal")


@located
def ode(circuit, input: str | None = None, output: str | None = None, *, rtol: float = 1e-10, pade: int | None = None):
    """The differential equation Q(D) y = P(D) x from the source ``input`` to the signal ``output``.

    Parameters
    ----------
    circuit : a flattened circuit (``netc.load``), or its ``netc.compilation``
    input : an independent source; default the circuit's only one (none: the
        homogeneous equation of a circuit without sources)
    output : a signal (``v(3)``, ``i(L1)``); default the only ``.print``/``.probe`` signal
    rtol : the rank tolerance of the orthogonal staircases
    pade : each transmission line's delay as Pade [N/N] states (``netc.compile``)

    Returns
    -------
    netc.compiler.lti.ode.DifferentialEquation
        ``q`` (monic) and ``p`` in descending powers of D = d/dt, ``y0`` =
        [y(0-), y'(0-), ...] from the circuit's ``IC=``, and what cancelled.
        Improper outputs (a capacitor's current fed by a source) are allowed:
        deg P > deg Q.

    Raises
    ------
    CircuitError
        When ``input`` or ``output`` is unknown, or not given and ambiguous.

    Examples
    --------
    The series RLC circuit with v_C(0) = 2, for the capacitor voltage and for the loop current:

    >>> import netc, numpy as np
    >>> e = netc.ode(netc.load("samples/course_series_rlc_ic_vc.cir"))
    >>> [np.round(v, 12).tolist() for v in (e.q, e.p, e.y0)]
    [[1.0, 3.0, 2.0], [2.0], [2.0, 0.0]]
    >>> e = netc.ode(netc.load("samples/course_series_rlc_ic_current.cir"))
    >>> [np.round(v, 12).tolist() for v in (e.q, e.p, e.y0)]
    [[1.0, 3.0, 2.0], [1.0, 0.0], [0.0, -2.0]]
    """
    from netc.compiler.circuit_ode import circuit_ode

    from .api import with_pade

    return circuit_ode(with_pade(circuit, pade), input=input, output=output, rtol=rtol)


def _is_circuit(system) -> bool:
    from netc.compiler import Compilation

    return isinstance(system, (Circuit, Compilation))


def _transfer(system, input: str | None, output: str | None):
    """(num, den, poles or None, input name, output name, title) of one SISO function of ``system``."""
    from netc.compiler import StateSpace, TransferFunction, compile_circuit, compile_model
    from netc.compiler.lti.siso import siso_transfer

    if _is_circuit(system):
        held = compile_circuit(system, None if output is None else [output])
        held.pick("output", None, option="--output SIG (output=)")  # the one output, or why not
        system, output = compile_model(held), None
    title = getattr(system, "title", "")
    if isinstance(system, StateSpace):
        A, B, C, D = system.dense()
        j = system.pick("input", input, option="--input SRC (input=)")
        i = system.pick("output", output, option="--output SIG (output=)")
        h = siso_transfer(A, B[:, j], C[i], [D[i, j]])
        return h.num, h.den, h.poles, system.inputs[j], system.outputs[i], title
    if isinstance(system, TransferFunction):
        if not system.is_proper:
            from netc.compiler.lti.realization import coefficients

            coefficients(system.num, system.den)  # raises: improper
        return system.num, system.den, system.poles, system.input or "x", system.output or "y", title
    num, den = system
    return num, den, None, input or "x", output or "y", title


def as_model(system, inputs: Sequence[str] | None = None, outputs: Sequence[str] | None = None):
    """``system`` as a ``StateSpace`` restricted to ``inputs`` and ``outputs`` (a circuit is compiled)."""
    from netc.compiler import StateSpace, compile_model

    if _is_circuit(system):
        model = compile_model(system, outputs=outputs)
        return model if inputs is None else model.select(inputs)
    if not isinstance(system, StateSpace):
        from netc.compiler.lti.realization import controllable_form

        num, den, _, i, o, title = _transfer(system, None, None)
        return controllable_form(num, den, input=i, output=o, title=title)
    return system if inputs is None and outputs is None else system.select(inputs, outputs)


def _scales(model):
    """The energy scales of a circuit's model (sqrt C, sqrt L per state), for where hidden modes live; else None."""
    from netc.compiler import CircuitModel

    return model.energy_scales if isinstance(model, CircuitModel) else None


@located
def realize(
    system, form: str = "controllable", *, input: str | None = None, output: str | None = None, rtol: float = 1e-10
):
    """A realization of ``system`` in ``form`` (one of ``REALIZATIONS``), as a ``StateSpace``.

    The canonical forms (``controllable``, ``observable``, ``modal``,
    ``jordan``; see ``netc.compiler.lti.realization``) realize one transfer function,
    from ``input`` to ``output``, with states ``q1 ... qn``. A circuit's or a
    model's function is in lowest terms, so its forms are minimal (the hidden
    modes are reported by ``netc.kalman``); a ``(num, den)`` pair is realized
    as given, common factors included. ``dual`` is the transposed model
    (A^T, C^T, B^T, D^T) of a circuit (with ``output`` if given) or model (for
    a transfer function: the dual of its controllable form, its observable
    form). ``minimal`` is ``StateSpace.minimal()`` of a circuit or model, and
    for a transfer function the controllable form of it in lowest terms.

    Raises
    ------
    CircuitError
        For an improper function, an unknown or ambiguous input or output.
    ValueError
        For an unknown ``form``.

    Examples
    --------
    Seed 001, example 1.11: the companion form of the RRLC circuit, with its direct term 1/R2:

    >>> import netc, numpy as np
    >>> m = netc.realize(netc.load("samples/s1_ex1_11_rrlc.cir"), "controllable")
    >>> [np.round(M, 12).tolist() for M in (m.A, m.B, m.C, m.D)]
    [[[0.0, 1.0], [-4.0, -6.0]], [[0.0], [1.0]], [[-2.0, -1.0]], [[0.5]]]

    Seed 000, exercise 6.4 (b), the Jordan form of (s^2 - 2)/(s^2 + 2s + 1):

    >>> m = netc.realize(([1, 0, -2], [1, 2, 1]), "jordan")
    >>> m.A.tolist(), m.B.ravel().tolist(), m.C.tolist(), m.D.tolist()
    ([[-1.0, 0.0], [1.0, -1.0]], [-1.0, -2.0], [[0.0, 1.0]], [[1.0]])

    Seed 001, example 1.13: p(p + 1)/(p + 1)^2 in lowest terms is p/(p + 1):

    >>> m = netc.realize(([1, 1, 0], [1, 2, 1]), "minimal")
    >>> [np.round(M, 12).tolist() for M in (m.A, m.B, m.C, m.D)]
    [[[-1.0]], [[1.0]], [[-1.0]], [[1.0]]]
    """
    from netc.compiler import StateSpace
    from netc.compiler.lti.realization import FORMS, canonical_form, controllable_form

    if form not in REALIZATIONS:
        raise ValueError(f"unknown form {form!r}; choose from {', '.join(REALIZATIONS)}")
    if form in FORMS:
        num, den, poles, i, o, title = _transfer(system, input, output)
        return canonical_form(num, den, form, poles=poles, input=i, output=o, title=title)
    if _is_circuit(system) or isinstance(system, StateSpace):
        model = as_model(system, None if input is None else [input], None if output is None else [output])
        return model.dual() if form == "dual" else model.minimal(rtol=rtol)
    num, den, _, i, o, title = _transfer(system, input, output)
    model = controllable_form(num, den, input=i, output=o, title=title)
    if form == "dual":
        return model.dual()
    num, den, poles, i, o, title = _transfer(model.minimal(rtol=rtol), None, None)
    return controllable_form(num, den, input=i, output=o, title=title)


def similarity(model_a, model_b, *, rtol: float = 1e-8):
    """T with T^-1 A T = A', T^-1 B = B', C T = C' (x_a = T x_b); see ``netc.compiler.lti.similarity``.

    Raises
    ------
    NotSimilarError
        When the models are not similar, saying why.

    Examples
    --------
    The controllable and observable forms of (s^2 + 2s - 1)/(s^3 + 2s^2 + 3s + 4) (seed 001, example 1.10):

    >>> import netc, numpy as np
    >>> a = netc.realize(([1, 2, -1], [1, 2, 3, 4]), "controllable")
    >>> b = netc.realize(([1, 2, -1], [1, 2, 3, 4]), "observable")
    >>> T = netc.similarity(a, b)
    >>> bool(np.allclose(np.linalg.solve(T, a.A @ T), b.A) and np.allclose(np.linalg.solve(T, a.B), b.B))
    True
    """
    from netc.compiler.lti.similarity import similarity as _similarity

    return _similarity(model_a, model_b, rtol=rtol)


@located
def controllability(system, *, inputs: Sequence[str] | None = None, rtol: float = 1e-10):
    """The controllability matrix, its rank and tolerance, and the uncontrollable modes with their elements.

    Examples
    --------
    >>> import netc
    >>> c = netc.controllability(netc.load("samples/s1_ex1_11_rrlc_cancellation.cir"))
    >>> c.rank, [(m.value.real, m.elements) for m in c.modes]
    (1, [(-2.0, ('C1', 'L1'))])
    """
    from netc.compiler.lti.controllability import controllability as _controllability

    model = as_model(system, inputs, None)
    return _controllability(model, rtol=rtol, scales=_scales(model))


@located
def observability(system, *, outputs: Sequence[str] | None = None, rtol: float = 1e-10):
    """The observability matrix, its rank and tolerance, and the unobservable modes with their elements."""
    from netc.compiler.lti.controllability import observability as _observability

    model = as_model(system, None, outputs)
    return _observability(model, rtol=rtol, scales=_scales(model))


@located
def kalman(system, *, inputs: Sequence[str] | None = None, outputs: Sequence[str] | None = None, rtol: float = 1e-10):
    """Controllability, observability, the hidden modes (classified, with their elements) and the minimal model.

    Examples
    --------
    >>> import netc
    >>> k = netc.kalman(netc.load("samples/s1_ex1_11_rrlc_cancellation.cir"))
    >>> from netc.compiler.report import hidden_mode_text
    >>> [hidden_mode_text(m) for m in k.hidden], k.minimal.shape
    (['-2 (uncontrollable; carried by v_C1 67%, i_L1 33%)'], (1, 1, 1))
    """
    from netc.compiler.lti.kalman import kalman as _kalman

    model = as_model(system, inputs, outputs)
    return _kalman(model, rtol=rtol, scales=_scales(model))
