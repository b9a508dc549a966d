"""Model-order reduction in ``import netc``: a model with few states and its measured error."""

from __future__ import annotations

from collections.abc import Sequence

from netc.netlist.circuit import Circuit

from .located import circuit_of, located

__all__ = ["reduce"]


@located
def reduce(
    circuit: Circuit,
    *,
    order: int | None = None,
    tol: float | None = None,
    method: str = "auto",
    band: tuple[float, float] | None = None,
    inputs: Sequence[str] | None = None,
    outputs: Sequence[str] | None = None,
):
    """A reduced model of ``circuit``: ``order`` states, or the fewest whose error is at most ``tol``.

    Parameters
    ----------
    circuit : a flattened circuit (``netc.load``); one with devices or behavioural sources is reduced as its
        small-signal circuit at the DC operating point (`netc.linearize`), as ``compile`` takes it
    order : the number of states of the reduced model
    tol : the largest error allowed, relative to each input/output pair's peak |H| on the grid
    method : ``"prima"`` (passive for RLC circuits), ``"balanced"`` (with an
        error bound; large models are reduced by PRIMA first) or ``"auto"``
        (PRIMA for RLC circuits, else balanced truncation); see ``netc.compiler.mor``
    band : (f1, f2) [Hz]: measure the error over this band (f1 = 0 includes DC),
        and expand PRIMA at points across it
    inputs : the sources that drive the model (default: every independent source)
    outputs : signals, as for ``netc.compile``

    Returns
    -------
    netc.compiler.mor.Reduction
        ``.model`` (a ``StateSpace`` with states ``z1 .. zN``, exported like a
        compiled model), ``.error`` (the largest relative error on the grid),
        ``.accuracy`` (per pair), ``.method``, ``.passivity``, ``.error_bound``
        (balanced truncation), ``.grid``, ``.to_json()``.

    Raises
    ------
    ValueError
        Both or neither of order and tol, a bad band or method.
    CircuitError
        An unknown input or output, a circuit without sources, balanced
        truncation of a model that is not asymptotically stable.

    Examples
    --------
    A three-section RC ladder to one state by balanced truncation, within its bound:

    >>> import netc
    >>> ladder = netc.parse('''rc ladder
    ... V1 in 0 AC 1
    ... R1 in 1 1k
    ... C1 1 0 1u
    ... R2 1 2 1k
    ... C2 2 0 1u
    ... R3 2 3 1k
    ... C3 3 0 1u
    ... ''')
    >>> r = netc.reduce(ladder, order=1, method="balanced", outputs=["v(3)"])
    >>> r.model.states, r.method, bool(r.accuracy.absolute <= r.error_bound)
    (('z1',), 'balanced', True)

    With as many states as the circuit has, PRIMA reproduces it:

    >>> r = netc.reduce(netc.load("samples/s0_ex6_3c_rc_cr_ladder.cir"), order=2)
    >>> r.method, r.exact, bool(r.error < 1e-12), r.passivity.passive
    ('prima', True, True, True)
    """
    from netc.compiler.mor import reduce_order

    held = getattr(circuit, "linearization", None)  # `located` gives a non-linear circuit's small-signal compilation
    circuit = circuit_of(circuit)
    found = reduce_order(circuit, order=order, tol=tol, method=method, band=band, inputs=inputs, outputs=outputs)
    return found if held is None else found.linearized(held)
