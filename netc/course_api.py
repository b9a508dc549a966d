"""The course toolkit of ``import netc``: two-ports, Thévenin and Norton equivalents, step and frequency metrics.

Each function is one call into ``netc.compiler`` (the DC values of a
Thévenin equivalent come from the solvers' operating point); the
conventions are those of DESIGN.md's "Course toolkit".
"""

from __future__ import annotations

from collections.abc import Sequence

from .located import located

__all__ = ["twoport", "thevenin", "step_metrics", "frequency_metrics", "ac_response_functions"]


@located
def twoport(subject, port1: Sequence[str], port2: Sequence[str], params: str = "z", *, z0: float = 50.0):
    """The two-port parameters between ``port1`` and ``port2`` (``netc.compiler.twoports.TwoPort``).

    ``params`` is ``"z"``, ``"y"``, ``"h"``, ``"g"``, ``"abcd"`` or ``"s"``
    (reference resistance ``z0`` [ohm]); each port is (first node, second
    node) and its current flows into the first. Every entry is a
    ``TransferFunction``; the result says whether the two-port is
    reciprocal and passive (and how that was decided).

    Examples
    --------
    A T network, 1 and 2 ohm arms and 3 ohm to ground: z11 = 4, z12 = z21 = 3, z22 = 5.

    >>> import netc
    >>> tee = netc.parse("tee\\nR1 1 2 1\\nR2 2 3 2\\nR3 2 0 3\\n")
    >>> z = netc.twoport(tee, ("1", "0"), ("3", "0"))
    >>> [[round(f.gain, 12) for f in row] for row in z.matrix], z.reciprocal
    ([[4.0, 3.0], [3.0, 5.0]], True)
    """
    from netc.compiler.twoports import two_port

    return two_port(subject, tuple(port1), tuple(port2), params, z0=z0)


def _operating_point(circuit, signals):
    from netc.compiler import build_descriptor
    from netc.solvers import operating_point

    return operating_point(build_descriptor(circuit, outputs=signals))


@located
def thevenin(subject, node: str, node2: str = "0"):
    """The Thévenin and Norton equivalents seen between ``node`` and ``node2`` (``netc.compiler.equivalents.Thevenin``).

    ``voc`` and ``isc`` are DC values (the operating point of the open and
    of the shorted port; ``isc`` flows from ``node`` through the short to
    ``node2``), ``zth`` is Z(s) with the sources zeroed, ``voc_s`` the
    open-port voltage per the sources' AC phasors.

    Examples
    --------
    A 10 V divider of two 1k resistors: Voc = 5 V, Zth = 500 ohm, Isc = 10 mA.

    >>> import netc
    >>> eq = netc.thevenin(netc.parse("divider\\nV1 1 0 10\\nR1 1 2 1k\\nR2 2 0 1k\\n"), "2")
    >>> round(eq.voc, 12), round(eq.zth.gain, 9), round(eq.isc, 12)
    (5.0, 500.0, 0.01)
    """
    from netc.compiler.equivalents import thevenin as _thevenin

    return _thevenin(subject, node, node2, operating_point=_operating_point)


@located
def step_metrics(subject, source: str | None = None, *, outputs: Sequence[str] | None = None) -> dict:
    """The unit step metrics of each output for a step of ``source`` from rest: ``{output: StepMetrics}``.

    Rise time (10-90 %), overshoot (a fraction), peak time, 2 % settling time
    and final value, from the exact response (``netc.compiler.lti.step_metrics``).
    ``subject`` is a circuit, its compilation or model, or a
    ``TransferFunction`` (then ``source`` and ``outputs`` are not used).

    Examples
    --------
    >>> import netc
    >>> rc = netc.parse("rc\\nV1 1 0 1\\nR1 1 2 1k\\nC1 2 0 1u\\n")
    >>> m = netc.step_metrics(rc, "V1", outputs=["v(2)"])["v(2)"]
    >>> round(m.rise_time / 1e-3, 9), round(m.settling_time / 1e-3, 9)  # tau ln 9, tau ln 50
    (2.197224577, 3.912023005)
    """
    from netc.compiler.lti.step_metrics import step_metrics as _step_metrics
    from netc.compiler.lti.transfer import TransferFunction

    if isinstance(subject, TransferFunction):
        return {subject.output: _step_metrics(subject)}
    from netc.compiler import compile_model

    model = compile_model(subject, outputs=outputs)
    source = source if source is not None else (model.inputs[0] if len(model.inputs) == 1 else None)
    return {output: _step_metrics(model, input=source, output=output) for output in model.outputs}


@located
def ac_response_functions(subject, outputs: Sequence[str] | None = None):
    """Each output's AC response as one transfer function: R(s) = sum_k U_k H_k(s) over the AC phasors U_k.

    What ``netc.ac`` sweeps, R(j 2 pi f), with its poles and zeros; the phasors
    must be real (AC phase 0 or 180 degrees). A ``TransferFunctions`` list.
    """
    from netc.compiler.functions import ac_response_functions as _functions

    return _functions(subject, outputs)


@located
def frequency_metrics(subject, outputs: Sequence[str] | None = None, *, loop: bool = False) -> dict:
    """The frequency-response metrics of each output's AC response: ``{output: FrequencyMetrics}``.

    -3 dB edges and bandwidth, peak, resonance and Q, and with ``loop`` the
    gain and phase margins of the response read as a loop gain
    (``netc.compiler.lti.frequency_metrics``). ``subject`` is a circuit (its
    AC response, ``ac_response_functions``) or a ``TransferFunction``.

    Examples
    --------
    >>> import netc
    >>> rc = netc.parse("rc\\nV1 1 0 AC 1\\nR1 1 2 1k\\nC1 2 0 1u\\n")
    >>> m = netc.frequency_metrics(rc, ["v(2)"])["v(2)"]
    >>> m.band, round(m.bandwidth_hz, 9)  # 1 / (2 pi R C)
    ('low-pass', 159.154943092)
    """
    from netc.compiler.lti.frequency_metrics import frequency_metrics as _frequency_metrics
    from netc.compiler.lti.transfer import TransferFunction

    functions = [subject] if isinstance(subject, TransferFunction) else ac_response_functions(subject, outputs)
    return {h.output: _frequency_metrics(h, loop=loop) for h in functions}
