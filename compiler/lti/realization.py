"""Canonical realizations of a transfer function: controllable, observable, modal and Jordan forms.

A SISO transfer function H(s) = N(s)/D(s) with D monic of degree n is
written H = d + N̄(s)/D(s), where d = b_n (0 unless H is biproper) and
N̄ = N - d D has degree < n; a_k and b̄_k are the coefficients of s^k in D
and N̄. The forms (states ``q1 ... qn``; seed 001, properties 2-4, and seed
000, section 6.6 and exercise 6.4):

``controllable``
    companion matrix with -a_0 ... -a_{n-1} in the last row, b = [0 ... 0 1]^T,
    c = [b̄_0 ... b̄_{n-1}], d. With Q(D) xi = x, q_k = xi^(k-1).
``observable``
    its dual: A = [[0 ... -a_0], [1 ... -a_1], ...], b = [b̄_0 ... b̄_{n-1}]^T,
    c = [0 ... 0 1], d.
``modal`` / ``jordan``
    one state per real pole p (A = p, b = its residue, c = 1); a real 2x2 block
    [[s, -w], [w, s]] per complex pair s ± jw with b = [Re r, Im r]^T and
    c = [2, 0], r the residue at s + jw; a pole of multiplicity m gets a lower
    Jordan block (1 below the diagonal, or I2 below 2x2 blocks) with
    c = [0 ... 0 1] and b = [r_m, ..., r_1]^T, r_j the coefficient of
    (s - p)^-j in the partial fractions. Both names give the same realization:
    it is diagonal (in real blocks) when the poles are simple.

The polynomials are realized as given: common factors of N and D stay
(the realization is then not minimal; ``StateSpace.minimal`` removes them).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from netc.compiler.report.terms import complex_number, number, signed_sum
from netc.netlist.diagnostics import CircuitError

from .model import StateSpace

__all__ = [
    "FORMS",
    "coefficients",
    "controllable_form",
    "observable_form",
    "jordan_form",
    "modal_form",
    "canonical_form",
]

#: the canonical forms of a transfer function
FORMS = ("controllable", "observable", "modal", "jordan")


def coefficients(num: Sequence[float], den: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """(num, den) as float arrays in descending powers, den monic, leading zeros dropped.

    Raises
    ------
    CircuitError
        When the denominator is zero or the function is improper (it has no
        (A, B, C, D) realization).
    """
    num = np.trim_zeros(np.atleast_1d(np.asarray(num, dtype=float)), "f")
    den = np.trim_zeros(np.atleast_1d(np.asarray(den, dtype=float)), "f")
    if den.size == 0:
        raise CircuitError.at(None, "the denominator is zero", "give the coefficients in descending powers, e.g. 1 2 1")
    if not np.all(np.isfinite(num)) or not np.all(np.isfinite(den)):
        raise CircuitError.at(None, "the coefficients must be finite numbers")
    if num.size > den.size:
        raise CircuitError.at(
            None,
            f"the transfer function is improper (numerator degree {num.size - 1} > denominator degree {den.size - 1}): "
            "no state-space model (A, B, C, D) realizes it",
            "its differential equation still exists: netc ode",
        )
    lead = den[0]
    num = num / lead if num.size else np.zeros(1)
    return num + 0.0, den / lead + 0.0


def _direct(num: np.ndarray, den: np.ndarray) -> tuple[float, np.ndarray]:
    """(d, b̄ in ascending powers, length n): H = d + N̄/D."""
    n = den.size - 1
    padded = np.concatenate([np.zeros(n + 1 - num.size), num])
    d = float(padded[0])
    nbar = padded[1:] - d * den[1:]
    return d, nbar[::-1].copy()


def _model(A, b, c, d, *, form, input, output, title, definitions, notes=()) -> StateSpace:
    n = A.shape[0]
    return StateSpace(
        A,
        np.reshape(b, (n, 1)),
        np.reshape(c, (1, n)),
        [[d]],
        states=[f"q{k + 1}" for k in range(n)],
        inputs=[input],
        outputs=[output],
        definitions=definitions,
        title=title,
        notes=(f"{form} canonical form",) + tuple(notes),
    )


def _companion(den: np.ndarray) -> np.ndarray:
    n = den.size - 1
    A = np.zeros((n, n))
    A[np.arange(n - 1), np.arange(1, n)] = 1.0
    if n:
        A[-1] = -den[1:][::-1]
    return A


def controllable_form(num, den, *, input: str = "x", output: str = "y", title: str = "") -> StateSpace:
    """The controllable (companion) canonical form of num/den (seed 001, properties 2-4).

    Examples
    --------
    Seed 001, example 1.10: (p^2 + 2p - 1)/(p^3 + 2p^2 + 3p + 4).

    >>> m = controllable_form([1, 2, -1], [1, 2, 3, 4])
    >>> m.A.tolist(), m.B.ravel().tolist(), m.C.tolist(), m.D.tolist()
    ([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-4.0, -3.0, -2.0]], [0.0, 0.0, 1.0], [[-1.0, 2.0, 1.0]], [[0.0]])
    """
    num, den = coefficients(num, den)
    n = den.size - 1
    d, nbar = _direct(num, den)
    b = np.zeros(n)
    if n:
        b[-1] = 1.0
    definitions = [f"q1 = xi, where Q(D) xi = {input}"] if n else []
    definitions += [f"q{k + 1} = d/dt q{k}" for k in range(1, n)]
    return _model(
        _companion(den),
        b,
        nbar,
        d,
        form="controllable",
        input=input,
        output=output,
        title=title,
        definitions=definitions,
    )


def observable_form(num, den, *, input: str = "x", output: str = "y", title: str = "") -> StateSpace:
    """The observable canonical form of num/den, the dual of the controllable one (seed 000, exercise 6.4 a).

    Examples
    --------
    Seed 000, exercise 6.4 (a): (s^2 - 2)/(s^2 + 2s + 1).

    >>> m = observable_form([1, 0, -2], [1, 2, 1])
    >>> m.A.tolist(), m.B.ravel().tolist(), m.C.tolist(), m.D.tolist()
    ([[0.0, -1.0], [1.0, -2.0]], [-3.0, -2.0], [[0.0, 1.0]], [[1.0]])
    """
    num, den = coefficients(num, den)
    n = den.size - 1
    d, nbar = _direct(num, den)
    c = np.zeros(n)
    if n:
        c[-1] = 1.0
    a = den[1:][::-1]
    definitions = []
    if n:
        last = f"q{n}"
        definitions = [
            f"q{k} = {signed_sum([(1, f'd/dt q{k + 1}'), (a[k], last), (-nbar[k], input)])}" for k in range(1, n)
        ]
        definitions.append(f"{last} = {signed_sum([(1, output), (-d, input)])}")
    return _model(
        _companion(den).T,
        nbar,
        c,
        d,
        form="observable",
        input=input,
        output=output,
        title=title,
        definitions=definitions,
    )


def _taylor(coefficients_: np.ndarray, point: complex, count: int) -> np.ndarray:
    """The first ``count`` Taylor coefficients of a polynomial (descending) at ``point``, ascending."""
    poly = np.asarray(coefficients_, dtype=complex)
    out = np.zeros(count, dtype=complex)
    for k in range(count):
        if poly.size == 0:
            break
        quotient = np.zeros(max(poly.size - 1, 0), dtype=complex)
        acc = 0j
        for i, c in enumerate(poly):  # synthetic division by (s - point)
            acc = acc * point + c
            if i < poly.size - 1:
                quotient[i] = acc
        out[k] = acc
        poly = quotient
    return out


def _divide_series(series: np.ndarray, a: complex) -> np.ndarray:
    """series(t) / (a + t), truncated to the same length."""
    out = np.zeros_like(series)
    for k in range(series.size):
        out[k] = (series[k] - (out[k - 1] if k else 0.0)) / a
    return out


def _clusters(values: np.ndarray, rtol: float) -> list[np.ndarray]:
    """Single-linkage clusters of ``values``: members closer than ``rtol`` (relative) are joined."""
    floor = 1e-12 * max(np.abs(values).max(initial=0.0), 1e-300)
    parent = list(range(values.size))

    def root(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for i in range(values.size):
        for j in range(i + 1, values.size):
            if abs(values[i] - values[j]) <= rtol * max(abs(values[i]), abs(values[j])) + floor:
                parent[root(i)] = root(j)
    groups: dict[int, list[complex]] = {}
    for i in range(values.size):
        groups.setdefault(root(i), []).append(values[i])
    return [np.array(g, dtype=complex) for g in groups.values()]


def _is_multiple(den: np.ndarray, point: complex, multiplicity: int, *, rtol: float) -> bool:
    """True when den and its first multiplicity - 1 derivatives vanish at ``point`` to ``rtol``.

    Each Taylor coefficient is compared with the same coefficient of the
    polynomial with |coefficients| at |point|, which bounds its rounding.
    """
    taylor = _taylor(den, point, multiplicity)
    bound = _taylor(np.abs(den), abs(point), multiplicity).real
    return bool(np.all(np.abs(taylor) <= rtol * np.maximum(bound, 1e-300)))


def _multiple_rtol(degree: int, poles_given: bool) -> float:
    """How nearly den must vanish (``_is_multiple``) for nearby roots to be one multiple root.

    Coefficients given alone are the data: a multiple root of them vanishes
    to the rounding of forming and evaluating them, a few ``degree`` eps
    (Horner's bound is 2 degree eps), so two distinct roots stay two unless
    den at their mean is that small. Poles from a model's eigenvalues are
    split by more than rounding when the model's Jordan chain is far from
    normal (a chain of gain 100 splits a triple pole to 4e5 eps), so den
    built from them is held to 1e-10.
    """
    return 1e-10 if poles_given else 64 * max(degree, 1) * float(np.finfo(float).eps)


def _multiplicities(
    den: np.ndarray, values: np.ndarray, *, vanish: float, rtol: float = 1e-2
) -> list[tuple[complex, int]]:
    """Roots with multiplicities: a cluster is one multiple root if den vanishes there to ``vanish``, else splits finer."""
    out = []
    for members in _clusters(values, rtol):
        if members.size == 1:
            out.append((complex(members[0]), 1))
        elif _is_multiple(den, complex(np.mean(members)), members.size, rtol=vanish):
            out.append((complex(np.mean(members)), members.size))
        elif rtol > 1e-9:
            out += _multiplicities(den, members, vanish=vanish, rtol=rtol / 10)
        else:
            out += [(complex(v), 1) for v in members]
    return out


def _pole_groups(den: np.ndarray, poles) -> list[tuple[complex, int]]:
    """(pole, multiplicity) with real poles exactly real and complex ones as exact conjugate pairs.

    Rounding splits a root of multiplicity m by about eps^(1/m) (1e-5 for a
    triple root), so nearby roots are first gathered loosely and kept as one
    multiple root only when den and its derivatives vanish there.
    """
    values = np.roots(den) if poles is None else np.asarray(poles, dtype=complex)
    groups = []
    vanish = _multiple_rtol(den.size - 1, poles is not None)
    for value, k in _multiplicities(den, values, vanish=vanish):
        if abs(value.imag) <= 1e-9 * max(abs(value), 1e-300):
            value = complex(value.real, 0.0)
        groups.append((value, k))
    upper = sorted(((v, k) for v, k in groups if v.imag > 0), key=lambda g: (g[0].real, g[0].imag))
    lower = sorted(((v, k) for v, k in groups if v.imag < 0), key=lambda g: (g[0].real, -g[0].imag))
    if len(upper) != len(lower) or any(k != kl for (_, k), (_, kl) in zip(upper, lower)):
        raise CircuitError.at(None, "the poles do not come in conjugate pairs: the coefficients are not real")
    real = sorted((g for g in groups if g[0].imag == 0), key=lambda g: g[0].real)
    return real + upper


def _residues(nbar_descending: np.ndarray, groups, pole: complex, multiplicity: int) -> np.ndarray:
    """r_1 ... r_m: the coefficients of (s - pole)^-j in the partial fractions of N̄/D."""
    series = _taylor(nbar_descending, pole, multiplicity)
    for other, k in groups:
        for value in [other] if other.imag == 0 else [other, np.conj(other)]:
            if value == pole:
                continue
            for _ in range(k):
                series = _divide_series(series, pole - value)
    return series[::-1]  # r_j = series[m - j]


def jordan_form(
    num, den, *, poles=None, input: str = "x", output: str = "y", title: str = "", form: str = "jordan"
) -> StateSpace:
    """The modal (Jordan) form of num/den: real poles, real 2x2 blocks, lower Jordan blocks (module docstring).

    ``poles`` may give the roots of ``den`` when they are known more
    accurately than ``numpy.roots`` finds them (from a model's eigenvalues).
    Nearby roots are one multiple pole when den and its derivatives vanish at
    their mean to rounding, or to 1e-10 relative when ``poles`` are given
    (``_multiple_rtol``): rounding splits a triple root by about 1e-5.

    Examples
    --------
    Seed 000, exercise 6.4 (b): (s^2 - 2)/(s + 1)^2 = 1 - 2/(s + 1) - 1/(s + 1)^2, so
    with A = [[-1, 0], [1, -1]] and c = [0, 1], b = [r_2, r_1] = [-1, -2] (the
    notes print [-3, -2]).

    >>> m = jordan_form([1, 0, -2], [1, 2, 1])
    >>> m.A.tolist(), m.B.ravel().tolist(), m.C.tolist(), m.D.tolist()
    ([[-1.0, 0.0], [1.0, -1.0]], [-1.0, -2.0], [[0.0, 1.0]], [[1.0]])
    """
    num, den = coefficients(num, den)
    n = den.size - 1
    d, nbar = _direct(num, den)
    nbar_descending = nbar[::-1]
    groups = _pole_groups(den, poles) if n else []
    A = np.zeros((n, n))
    b, c = np.zeros(n), np.zeros(n)
    definitions, repeated = [], []
    i = 0
    for pole, m in groups:
        r = _residues(nbar_descending, groups, pole, m)  # r[j - 1] = r_j
        if m > 1:
            repeated.append(f"{complex_number(pole)}{' (and its conjugate)' if pole.imag else ''} x{m}")
        if pole.imag == 0:
            for k in range(m):
                A[i + k, i + k] = pole.real
                if k:
                    A[i + k, i + k - 1] = 1.0
                b[i + k] = r[m - k - 1].real
            c[i + m - 1] = 1.0
            label = f"the pole {number(pole.real)}"
            if m > 1:
                definitions += [f"q{i + k + 1}: Jordan chain of {label} (x{m}), link {k + 1} of {m}" for k in range(m)]
            else:
                definitions.append(f"q{i + 1}: the mode e^({number(pole.real)} t) of {label}")
            i += m
        else:
            sigma, omega = pole.real, pole.imag
            block = np.array([[sigma, -omega], [omega, sigma]])
            for k in range(m):
                j = i + 2 * k
                A[j : j + 2, j : j + 2] = block
                if k:
                    A[j : j + 2, j - 2 : j] = np.eye(2)
                rk = r[m - k - 1]
                b[j : j + 2] = rk.real, rk.imag
            c[i + 2 * m - 2] = 2.0
            label = f"the poles {complex_number(pole, conjugates=True)}" + (f" (x{m})" if m > 1 else "")
            for k in range(m):
                j = i + 2 * k + 1
                link = f", link {k + 1} of {m}" if m > 1 else ""
                definitions += [f"q{j}: real part of the mode of {label}{link}", f"q{j + 1}: imaginary part{link}"]
            i += 2 * m
    notes = [f"repeated poles {', '.join(repeated)}: lower Jordan blocks, c = [0 ... 0 1] on each"] if repeated else []
    return _model(A, b, c, d, form=form, input=input, output=output, title=title, definitions=definitions, notes=notes)


def modal_form(num, den, *, poles=None, input: str = "x", output: str = "y", title: str = "") -> StateSpace:
    """The modal form of num/den (seed 000, section 6.6 d): ``jordan_form`` under its other name.

    Examples
    --------
    Seed 002, example 1.5: (s + 1)/((s + 2)(s^2 + 2s + 5)); the residues are -1/5 at
    -2 and 1/10 - j/5 at -1 + 2j.

    >>> m = modal_form([1, 1], np.polymul([1, 2], [1, 2, 5]))
    >>> np.round(m.A, 12).tolist(), np.round(m.B.ravel(), 12).tolist(), m.C.tolist()
    ([[-2.0, 0.0, 0.0], [0.0, -1.0, -2.0], [0.0, 2.0, -1.0]], [-0.2, 0.1, -0.2], [[1.0, 2.0, 0.0]])
    """
    return jordan_form(num, den, poles=poles, input=input, output=output, title=title, form="modal")


def canonical_form(
    num, den, form: str, *, poles=None, input: str = "x", output: str = "y", title: str = ""
) -> StateSpace:
    """The realization of num/den in ``form`` (one of ``FORMS``)."""
    if form == "controllable":
        return controllable_form(num, den, input=input, output=output, title=title)
    if form == "observable":
        return observable_form(num, den, input=input, output=output, title=title)
    if form in ("modal", "jordan"):
        return jordan_form(num, den, poles=poles, input=input, output=output, title=title, form=form)
    raise ValueError(f"unknown form {form!r}; choose from {', '.join(FORMS)}")
