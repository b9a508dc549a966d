"""Two-ports, Thévenin equivalents and step and frequency metrics as a person reads them.

Times and frequencies are written with the unit that suits them (``1.5 ms``,
``159.2 kHz``: ``with_unit``), numbers to the precision of ``terms.number``.
"""

from __future__ import annotations

import math

from netc.compiler.lti.roots import group_roots

from .terms import complex_number, number
from .transfer import fraction_text

__all__ = ["with_unit", "twoport_text", "thevenin_text", "step_metrics_text", "frequency_metrics_text"]

_PREFIXES = ((1e9, "G"), (1e6, "M"), (1e3, "k"), (1.0, ""), (1e-3, "m"), (1e-6, "µ"), (1e-9, "n"), (1e-12, "p"))


def with_unit(value: float | None, unit: str) -> str:
    """``value`` with an SI prefix that leaves 1 to 1000 before the unit: ``with_unit(1.5e-3, "s")`` is ``1.5 ms``.

    >>> with_unit(1.5e-3, "s"), with_unit(159154.9431, "Hz"), with_unit(0.0, "V"), with_unit(None, "s")
    ('1.5 ms', '159.1549431 kHz', '0 V', 'none')
    """
    if value is None:
        return "none"
    if value == 0 or not math.isfinite(value):
        return f"{number(value) if math.isfinite(value) else ('inf' if value > 0 else '-inf')} {unit}"
    scale, prefix = next(((s, p) for s, p in _PREFIXES if abs(value) >= s * (1 - 5e-11)), _PREFIXES[-1])
    return f"{number(value / scale)} {prefix}{unit}"


def _roots(label: str, roots) -> str:
    shown = ", ".join(complex_number(r) + (f" (x{k})" if k > 1 else "") for r, k in group_roots(roots))
    return f"  {label}: {shown or 'none'}"


def twoport_text(twoport, title: str = "") -> str:
    """Each entry as a fraction with its zeros and poles, then reciprocity and passivity."""
    (a, b), (c, d) = twoport.port1, twoport.port2
    z0 = f", z0 = {number(twoport.z0)} ohm" if twoport.z0 is not None else ""
    lines = [title] if title else []
    lines += [f"{twoport.params} parameters: {twoport.meaning}{z0}",
              f"port 1 = ({a}, {b}), port 2 = ({c}, {d}); port currents flow into the first node"]  # fmt: skip
    if twoport.removed:
        lines.append(f"removed, as the ports' own sources: {', '.join(twoport.removed)}; every other source zeroed")
    for row in twoport.matrix:
        for f in row:
            lines += [fraction_text(f), _roots("zeros", f.zeros), _roots("poles", f.poles)]
    relation = {"abcd": "AD - BC = 1", "h": "h12 = -h21", "g": "g12 = -g21"}.get(
        twoport.params, f"{twoport.params}12 = {twoport.params}21"
    )
    lines.append(
        f"reciprocal: {'yes' if twoport.reciprocal else 'no'} ({relation} {'holds' if twoport.reciprocal else 'fails'})"
    )
    verdict = {True: "yes", False: "no", None: "undecided"}[twoport.passivity.passive]
    lines.append(f"passive: {verdict} ({twoport.passivity.method}: {twoport.passivity.reason})")
    return "\n".join(lines) + "\n"


def thevenin_text(equivalent, title: str = "") -> str:
    """Voc, Zth, Isc, the Norton admittance and Voc(s), and what is missing and why."""
    eq = equivalent
    lines = [title] if title else []
    lines.append(f"Thévenin and Norton equivalents between {eq.node} and {eq.node2}")
    lines.append(f"  Voc = {with_unit(eq.voc, 'V')} (DC, the port open)" if eq.voc is not None else "  Voc: none")
    if eq.zth is not None:
        lines.append("  " + fraction_text(eq.zth).replace("\n", "\n  ").replace("Z(s) = ", "Zth(s) = ", 1))
        dc = eq.zth.dc_gain
        lines.append(f"    Zth(0) = {number(dc)} ohm" if dc is not None else "    Zth(0): infinite (a pole at s = 0)")
    else:
        lines.append("  Zth: infinite")
    isc = f"  Isc = {with_unit(eq.isc, 'A')} (DC, from {eq.node} through a short to {eq.node2})"
    lines.append(isc if eq.isc is not None else "  Isc: none")
    if eq.yn is not None:
        lines.append("  " + fraction_text(eq.yn).replace("\n", "\n  ").replace("Y(s) = ", "Yn(s) = ", 1))
    if eq.voc_s is not None:
        lines.append("  " + fraction_text(eq.voc_s).replace("\n", "\n  "))
    lines += [f"  note: {note}" for note in eq.notes]
    return "\n".join(lines) + "\n"


def _fraction(value: float | None) -> str:
    return "none" if value is None else f"{number(100 * value)} %"


def step_metrics_text(metrics) -> str:
    """The step metrics of one output, one per line."""
    m = metrics
    lines = [f"step metrics of {m.output} (unit step of {m.input}, from rest)"]
    lines.append(f"  final value = {number(m.final_value)}" if m.final_value is not None else "  final value: none")
    if m.rise_time is not None:
        lines += [
            f"  rise time (10-90 %) = {with_unit(m.rise_time, 's')}",
            f"  overshoot = {_fraction(m.overshoot)}",
            f"  peak time = {with_unit(m.peak_time, 's')}" + (f" (peak {number(m.peak_value)})" if m.peak_value is not None else ""),
            f"  settling time (2 %) = {with_unit(m.settling_time, 's')}",
        ]  # fmt: skip
        if m.undershoot:
            lines.append(f"  undershoot = {_fraction(m.undershoot)}")
    if m.note:
        lines.append(f"  note: {m.note}")
    return "\n".join(lines) + "\n"


def _db(value: float | None) -> str:
    return "none" if value is None else ("-inf dB" if value == -math.inf else f"{number(value)} dB")


def frequency_metrics_text(metrics) -> str:
    """The frequency metrics of one response, one per line (the margins when read as a loop gain)."""
    m = metrics
    lines = [f"frequency metrics of {m.output}" + (f" per {m.input}" if m.input else "") + f": {m.band}"]
    if m.band != "none":
        lines.append(f"  reference level = {_db(m.reference_db)}; -3 dB edges: low {with_unit(m.low_edge_hz, 'Hz')}, "
                     f"high {with_unit(m.high_edge_hz, 'Hz')}")  # fmt: skip
        lines.append(f"  bandwidth = {with_unit(m.bandwidth_hz, 'Hz')}" if m.bandwidth_hz is not None else
                     "  bandwidth: " + ("infinite (a high-pass)" if m.band == "high-pass" else "none"))  # fmt: skip
    peak_at = "infinite frequency" if m.peak_hz == math.inf else with_unit(m.peak_hz, "Hz")
    lines.append(f"  peak = {_db(m.peak_db)} at {peak_at}; DC level = {_db(m.dc_gain_db)}")
    if m.q is not None:
        resonance = (
            f", resonance at {with_unit(m.resonance_hz, 'Hz')}" if m.resonance_hz is not None else ", no resonance peak"
        )
        lines.append(f"  second order: fn = {with_unit(m.natural_hz, 'Hz')}, zeta = {number(m.damping_ratio)}, "
                     f"Q = {number(m.q)}{resonance}")  # fmt: skip
    if m.loop:
        gm = ("infinite (the phase never reaches -180 deg)" if m.gain_margin_db is None
              else f"{_db(m.gain_margin_db)} at {with_unit(m.phase_crossover_hz, 'Hz')}")  # fmt: skip
        pm = ("none (|L| never crosses 1)" if m.phase_margin_deg is None
              else f"{number(m.phase_margin_deg)} deg at {with_unit(m.gain_crossover_hz, 'Hz')}")  # fmt: skip
        stable = {True: "stable", False: "unstable", None: "undecided"}[m.closed_loop_stable]
        lines += [f"  gain margin = {gm}", f"  phase margin = {pm}", f"  closed loop L/(1 + L): {stable}"]
    if m.note:
        lines.append(f"  note: {m.note}")
    return "\n".join(lines) + "\n"
