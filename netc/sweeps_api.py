"""The sweep functions of ``import netc``: ``.dc`` sweeps and netlists read once for other parameter values."""

from __future__ import annotations

import os
from collections.abc import Sequence

from netc.located import located
from netc.netlist.circuit import Circuit, DcSweep
from netc.netlist.diagnostics import CircuitError
from netc.netlist.limits import Limits

__all__ = ["deck", "dc_sweep", "parse_dc_sweep", "sweep_warnings", "ac_steps", "monte_carlo"]


def deck(path: str | os.PathLike | None = None, *, text: str | None = None, filename: str = "<string>",
         limits: Limits = Limits(), sandbox: str | os.PathLike | None = None):  # fmt: skip
    """A netlist read once, to build its circuit again with other ``.param`` values (``netc.netlist.variants.Deck``).

    Give the file's ``path``, or its ``text`` (named ``filename`` in diagnostics).

    Examples
    --------
    >>> import netc
    >>> d = netc.deck(text="divider\\n.param r=1k\\nV1 1 0 1\\nR1 1 2 1k\\nR2 2 0 {r}\\n")
    >>> netc.operating_point(d.circuit(params={"r": 3e3}))["v(2)"]
    0.75
    """
    from netc.netlist.variants import Deck

    if (path is None) == (text is None):
        raise ValueError("give the netlist's path or its text")
    if text is not None:
        return Deck.parse(text, filename, limits=limits, sandbox=sandbox)
    return Deck.load(path, limits=limits, sandbox=sandbox)


def parse_dc_sweep(text: str, circuit: Circuit) -> DcSweep:
    """``"NAME START STOP STEP"`` (as on a ``.dc`` card; ``param NAME ...`` also) as a sweep of ``circuit``.

    NAME is an independent source, a resistor, ``TEMP`` or (anything else) a top-level parameter.

    Raises
    ------
    NetlistError
        When the text is not four such words or the step does not lead from START to STOP.
    """
    from netc.netlist.values import read_number

    words = text.split()
    if len(words) == 5 and words[0].lower() == "param":
        words = words[1:]
    numbers = [read_number(w) for w in words[1:]]
    if len(words) != 4 or any(n is None for n in numbers):
        raise ValueError(f"cannot read the sweep {text.strip()!r}: "
                         'write "NAME START STOP STEP", e.g. "V1 0 5 0.1" or "R1 1k 10k 1k"')  # fmt: skip
    name = words[0]
    start, stop, step = (n.value for n in numbers)
    if circuit.has_element(name) and circuit.element(name).kind in ("vsource", "isource"):
        kind, name = "source", circuit.element(name).name
    elif circuit.has_element(name) and circuit.element(name).kind == "resistor":
        kind, name = "resistor", circuit.element(name).name
        if min(start, stop) <= 0:
            raise ValueError(f"the sweep {text.strip()!r}: a resistance must be positive")
    elif name.lower() == "temp":
        kind, name = "temp", "TEMP"
    else:
        kind = "param"
    if step == 0 or (stop - start) * step < 0:
        raise ValueError(f"the sweep {text.strip()!r}: the step {step:g} does not lead from {start:g} to {stop:g}")
    return DcSweep(name, start, stop, step, None, kind)


def dc_sweep(subject, *, sweep: str | DcSweep | None = None, sweep2: str | DcSweep | None = None,
             outputs: Sequence[str] | None = None):  # fmt: skip
    """The DC operating point of ``outputs`` over one sweep or two nested ones (default: the netlist's ``.dc``).

    ``subject`` is a circuit or a ``netc.deck`` (a deck also sweeps ``TEMP``
    and parameters, building the netlist again at each of their values).
    ``sweep`` is ``"NAME START STOP STEP"`` (see `parse_dc_sweep`) or a
    ``DcSweep``; ``sweep2`` the outer one. Returns a
    ``netc.solvers.dc_sweep.DcSweepResult``: ``values`` (and ``values2``) and
    ``outputs`` {signal: array}, (n1,) for one sweep, (n2, n1) for two.

    Examples
    --------
    >>> import netc
    >>> ckt = netc.parse("divider\\nV1 1 0 1\\nR1 1 2 1k\\nR2 2 0 1k\\n")
    >>> r = netc.dc_sweep(ckt, sweep="R2 1k 3k 1k", outputs=["v(2)"])
    >>> r.values.tolist(), r.outputs["v(2)"].round(12).tolist()
    ([1000.0, 2000.0, 3000.0], [0.5, 0.666666666667, 0.75])
    """
    circuit, rebuild = (subject, None) if isinstance(subject, Circuit) else (subject.base, subject.circuit)
    return _dc_sweep(circuit, rebuild, sweep, sweep2, outputs)


@located(linearize=False)
def _dc_sweep(circuit: Circuit, rebuild, sweep, sweep2, outputs):
    """`dc_sweep` of a circuit, its errors about the whole circuit placed at the netlist's first line."""
    from netc.solvers.dc_sweep import dc_sweep as _solve

    card = circuit.analysis(DcSweep)
    if sweep is None:
        if card is None:
            raise CircuitError.at(None, "the netlist has no .dc line", 'give a sweep, e.g. --sweep "V1 0 5 0.1"')
        sweep, sweep2 = card, card.sweep2 if sweep2 is None else sweep2
    inner = parse_dc_sweep(sweep, circuit) if isinstance(sweep, str) else sweep
    outer = parse_dc_sweep(sweep2, circuit) if isinstance(sweep2, str) else sweep2
    if outer is not None and outer.sweep2 is not None:
        raise ValueError("an outer sweep has no sweep of its own")
    inner = DcSweep(inner.source, inner.start, inner.stop, inner.step, inner.span, inner.kind, outer)
    from netc.vector_forms import with_forms

    results = []

    def solve(signals):
        results.append(_solve(circuit, inner, outputs=signals, rebuild=rebuild))
        return results[-1].outputs

    formed = with_forms(circuit, outputs, solve)
    if formed is None:
        solve(outputs)
        return results[-1]
    return results[-1]._replace(outputs=formed)  # vector forms of the outputs (netc.vector_forms)


def sweep_warnings(circuit: Circuit) -> list:
    """Warnings for ``netc op``: a ``.dc`` card asks for a sweep, which the operating point alone does not run."""
    from netc.netlist.diagnostics import warning

    sweep = circuit.analysis(DcSweep)
    if sweep is None:
        return []
    return [warning(sweep.span, f"the netlist asks for a .dc sweep of {sweep.source}; netc op gives the operating "
                    "point at the values as written", "run netc dc for the sweep")]  # fmt: skip


def ac_steps(deck, points=None, *, freqs=None, outputs: Sequence[str] | None = None):
    """The AC response at every step, the MNA structure reused: ``(freqs, [(point, {signal: complex array})])``.

    ``deck`` is a ``netc.deck``; ``points`` are dicts name -> value as
    ``Deck.at`` takes them (default: every combination of the netlist's
    ``.step`` cards); ``freqs`` [Hz] default to the netlist's ``.ac`` line.
    Each step's response equals ``netc.ac`` of the edited netlist to rounding
    (``netc.solvers.ac_steps``).

    Examples
    --------
    >>> import netc
    >>> d = netc.deck(text="rc\\nV1 1 0 AC 1\\nR1 1 2 1k\\nC1 2 0 1u\\n.step R1 list 1k 2k\\n")
    >>> f, steps = netc.ac_steps(d, freqs=[0.0], outputs=["v(2)"])
    >>> [(point, float(abs(y["v(2)"][0]))) for point, y in steps]
    [({'R1': 1000.0}, 1.0), ({'R1': 2000.0}, 1.0)]
    """
    import numpy as np

    from netc.netlist.circuit import AcSweep
    from netc.netlist.steps import step_points
    from netc.solvers import sweep_frequencies
    from netc.solvers.ac_steps import ac_steps as _ac_steps

    points = step_points(deck.base.steps) if points is None else list(points)
    if freqs is None:
        card = deck.base.analysis(AcSweep)
        if card is None:
            raise CircuitError.at(None, "the netlist has no .ac line", "give the frequencies")
        freqs = sweep_frequencies(card.variation, card.points, card.fstart, card.fstop)
    freqs = np.atleast_1d(np.asarray(freqs, dtype=float))
    responses = _ac_steps((deck.at(p) for p in points), freqs, outputs)
    return freqs, list(zip(points, responses))


def monte_carlo(deck, runs: int, *, seed: int):
    """The circuits of ``runs`` Monte Carlo runs of a ``netc.deck``: ``agauss``, ``gauss``, ``aunif``, ``unif`` drawn anew.

    Run k is ``deck.monte_carlo(k, seed)``: the same seed gives the same runs
    (``netc.netlist.functions`` says what each function draws).

    Examples
    --------
    >>> import netc
    >>> d = netc.deck(text="mc\\nV1 1 0 1\\nR1 1 2 1k\\nR2 2 0 {agauss(1k, 100, 1)}\\n")
    >>> first = [c.element("R2").resistance for c in netc.monte_carlo(d, 3, seed=7)]
    >>> again = [c.element("R2").resistance for c in netc.monte_carlo(d, 3, seed=7)]
    >>> first == again, len(set(first)), d.base.element("R2").resistance
    (True, 3, 1000.0)
    """
    for run in range(runs):
        yield deck.monte_carlo(run, seed)
