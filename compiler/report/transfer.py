"""Transfer functions as a person reads them: the fraction, the factored form, and what the course asks next."""

from __future__ import annotations

from netc.compiler.lti.roots import group_roots

from .terms import complex_number, factor_list, factors, lone_factor, number, polynomial

__all__ = ["fraction_text", "natural_modes", "transfer_text"]

#: the unit of the value at s = 0 of an impedance (Z) and an admittance (Y)
_IMMITTANCE_UNITS = {"Z": "ohm", "Y": "S"}


def fraction_text(function) -> str:
    """``H(s) = v(3)/V1``, then H as a fraction of polynomials and in factored form, one per line.

    Examples
    --------
    >>> from netc.compiler.lti.transfer import TransferFunction
    >>> print(fraction_text(TransferFunction([], [-1, -2], 2.0, input="V1", output="v(3)")))
    H(s) = v(3)/V1
      = (2) / (s^2 + 3 s + 2)
      = 2 / ((s + 2) (s + 1))
    """
    h = function
    name = f"{h.symbol}(s) = {h.output}/{h.input}" if h.input else f"{h.symbol}(s)"
    fraction = f"({polynomial(h.num)}) / ({polynomial(h.den)})"
    factored = number(h.gain) + (" " + factors(h.zeros) if h.zeros.size else "")
    if h.poles.size:
        parts = factor_list(h.poles)
        below = " ".join(parts)
        factored += f" / {below}" if lone_factor(parts) else f" / ({below})"
    return f"{name}\n  = {fraction}\n  = {factored}"


def _rate(value: float) -> str:
    """``-2 t``, ``-t``, ``3 t``: the exponent of a mode."""
    text = number(value)
    return {"1": "t", "-1": "-t"}.get(text, f"{text} t")


def natural_modes(function) -> list[str]:
    """The natural modes of H: t^k e^(p t), or e^(s t) cos/sin(w t) for a complex pair s ± jw.

    >>> from netc.compiler.lti.transfer import TransferFunction
    >>> natural_modes(TransferFunction([], [-1, -1, -2 + 3j, -2 - 3j], 1.0))
    ['exp(-2 t) cos(3 t)', 'exp(-2 t) sin(3 t)', 'exp(-t)', 't exp(-t)']
    """
    modes = []
    for root, multiplicity in group_roots(function.poles):
        if root.imag < 0:
            continue
        for k in range(multiplicity):
            tk = "" if k == 0 else ("t " if k == 1 else f"t^{k} ")
            if root.imag == 0:
                modes.append(f"{tk}exp({_rate(root.real)})" if root.real else (tk.strip() or "1"))
            else:
                envelope = f"exp({_rate(root.real)}) " if root.real else ""
                w = number(root.imag)
                modes.append(f"{tk}{envelope}cos({w} t)")
                modes.append(f"{tk}{envelope}sin({w} t)")
    return modes


def transfer_text(function) -> str:
    """What ``netc tf`` prints for one function: ``fraction_text``, DC gain, zeros, poles, modes, stability, order."""
    h = function
    lines = [fraction_text(h)]
    dc = h.dc_gain
    if h.symbol in _IMMITTANCE_UNITS:  # an impedance or admittance has a value at s = 0, not a gain
        unit = _IMMITTANCE_UNITS[h.symbol]
        lines.append(
            f"  {h.symbol}(0) = {number(dc)} {unit}"
            if dc is not None
            else f"  {h.symbol}(0): infinite (a pole at s = 0)"
        )
    else:
        lines.append(f"  DC gain H(0) = {number(dc)}" if dc is not None else "  DC gain: none (a pole at s = 0)")
    for label, roots in (("zeros", h.zeros), ("poles", h.poles)):
        shown = ", ".join(complex_number(r) + (f" (x{k})" if k > 1 else "") for r, k in group_roots(roots))
        lines.append(f"  {label}: {shown or 'none'}")
    modes = natural_modes(h)
    lines.append(f"  natural modes: {', '.join(modes) if modes else 'none'}")
    stability = h.stability()
    lines.append(
        f"  stability: {stability['asymptotic']} (asymptotic); BIBO {'stable' if stability['bibo'] else 'unstable'}"
    )
    if not h.is_proper:
        lines.append("  improper: more zeros than poles, so not BIBO stable")
    order = h.second_order()
    if order and "time_constant" in order:
        lines.append(f"  first order: tau = {number(order['time_constant'])} s")
    elif order:
        lines.append(
            f"  second order: wn = {number(order['natural_frequency'])} rad/s, zeta = {number(order['damping_ratio'])}"
        )
    return "\n".join(lines) + "\n"
