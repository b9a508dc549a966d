"""ngspice's vector forms as outputs: ``vdb(out)``, ``vm``, ``vp``, ``vr``, ``vi`` (and ``idb(X)``...).

The analyses compute the signals themselves (``v(out)``); the forms are
taken of the results, under the requested names in the circuit's spelling:
``20 log10 |x|``, ``|x|``, the phase in radians (ngspice's unit), the real
and the imaginary part. An AC result stays complex (its imaginary part
zero), a transient or DC one real.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

import numpy as np

__all__ = ["with_forms", "take_form", "canonical_name"]


def take_form(form: str | None, values):
    """The vector form ``form`` (``"db"``, ``"m"``, ``"p"``, ``"r"``, ``"i"``, or None: the values) of ``values``."""
    if form is None:
        return values
    x = np.asarray(values)
    with np.errstate(divide="ignore"):  # 20 log10 |0| is -inf, as ngspice prints it
        return _taken(form, x)


def _taken(form: str, x: np.ndarray):
    taken = {
        "db": lambda: 20.0 * np.log10(np.abs(x)),
        "m": lambda: np.abs(x),
        "p": lambda: np.angle(x),
        "r": lambda: x.real,
        "i": lambda: x.imag if np.iscomplexobj(x) else np.zeros_like(x),
    }[form]()
    return taken.astype(complex) if np.iscomplexobj(x) else taken


def with_forms(circuit, outputs: Sequence | None, compute: Callable[[Sequence | None], Mapping]) -> dict | None:
    """``compute(outputs)`` with any vector forms among ``outputs`` (default: the netlist's) taken of its results.

    Returns None when no output has a form: the caller runs ``compute`` as it is.
    """
    from netc.netlist.signals import Signal, parse_signal

    requested = (
        list(circuit.outputs) if outputs is None else [o if isinstance(o, Signal) else parse_signal(o) for o in outputs]
    )
    if not any(s.form for s in requested):
        return None
    named = [
        (canonical_name(circuit, signal), signal.form, canonical_name(circuit, signal.base)) for signal in requested
    ]
    results = compute(list(dict.fromkeys(base for _, _, base in named)))
    return {name: take_form(form, results[base]) for name, form, base in named}


def canonical_name(circuit, signal) -> str:
    """The result name of ``signal`` (a ``Signal``) in ``circuit``'s spelling, its form kept (``vdb(out)``).

    Raises CircuitError for a signal naming no node or element of the circuit.
    """
    from netc.compiler import resolve_outputs

    (canonical,) = resolve_outputs(circuit, [signal.base])
    base = str(canonical)
    return base if signal.form is None else base.replace("(", f"{signal.form}(", 1)
