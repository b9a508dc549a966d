"""Small-signal noise analysis by the adjoint method, with ngspice's sweep and integration.

At each frequency one transposed solve (sE - A)^T z = c, where c picks the
output v(out) - v(ref) from the MNA unknowns, gives the transfer from every
current injection to the output at once: a generator entering rows r with
weights w reaches the output as z[r] . w. Each generator's output noise is
|z[r] . w|^2 S(f) [V^2/Hz]; the generators are uncorrelated, so the output
noise is their sum. The input-referred noise divides by |H|^2, H being the
transfer from the input source (at unit AC value, whatever its ``AC`` part
says, as in ngspice) to the output, which z gives too: H = z . b.

Totals are integrated as ngspice's ``Nintegrate`` does: between two sweep
points each generator's density is taken as a power law a f^k through both
points, integrated exactly; the input-referred total integrates each
generator's density divided by the gain at the upper end of each interval.
ngspice prints the totals as square roots (V or A rms), and so does this.

References
----------
R. Rohrer, L. Nagel, R. Meyer, L. Weber, "Computationally efficient
electronic-circuit noise calculations", IEEE J. Solid-State Circuits 6(4), 1971.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.linalg import lapack

from netc.compiler.mna.descriptor import Descriptor
from netc.compiler.mna.noise import NoiseSources
from netc.netlist.diagnostics import CircuitError

from .ordering import lapack_band, permuted, toward

__all__ = ["NoiseSpectrum", "noise", "noise_frequencies"]

#: ngspice's floors: the smallest number it takes the log of, and the smallest |gain|^2
_MIN_LOG = 1e-38
_MIN_GAIN = 1e-20
#: ngspice's slopes below which a spectrum counts as flat, and k + 1 as zero (N_INTFTHRESH, N_INTUSELOG)
_FLAT = 1e-10
_LOG_FORM = 1e-10
#: ngspice's default reltol, which lets the last point pass fstop by a little
_RELTOL = 1e-3
#: the widest half-band given to LAPACK's banded LU; wider goes to SuperLU
_BANDED = 64
#: the densities integrated at once (a block of frequencies times every generator), to stay in cache
_BLOCK = 1 << 17


@dataclass(frozen=True)
class NoiseSpectrum:
    """The noise of one output over a sweep.

    Attributes
    ----------
    freq : frequencies [Hz]
    onoise : output noise density [V/sqrt(Hz)]
    inoise : input-referred noise density [V/sqrt(Hz) for a V input, A/sqrt(Hz) for an I input]
    contributions : element -> its output noise density [V^2/Hz], every generator of the element summed
    gain : the complex transfer from the input source to the output
    onoise_total, inoise_total : the integrated noise [V rms, or A rms input-referred to an I source]
    contribution_totals : element -> its integrated output noise [V rms]
    """

    freq: np.ndarray
    onoise: np.ndarray
    inoise: np.ndarray
    contributions: dict[str, np.ndarray]
    gain: np.ndarray
    onoise_total: float
    inoise_total: float
    contribution_totals: dict[str, float]

    def to_json(self, *, arrays: bool = False) -> dict:
        """``{"freq", "onoise", "inoise", "contributions", "onoise_total", "inoise_total", "contribution_totals"}``.

        Units: ``freq`` Hz; ``onoise`` V/sqrt(Hz); ``inoise`` V/sqrt(Hz)
        (A/sqrt(Hz) when the input is a current source); ``contributions`` each
        element's output noise density in V^2/Hz; ``onoise_total`` and
        ``inoise_total`` the integrated noise in V rms (A rms), as ngspice prints
        them; ``contribution_totals`` each element's integrated output noise in V rms.
        The spectra are lists, or with ``arrays`` the arrays themselves, for a
        writer that encodes arrays directly (`netc.compiler.exporters.json_text`).
        """
        listed = (lambda values: values) if arrays else (lambda values: values.tolist())  # noqa: E731
        return {
            "freq": listed(self.freq),
            "onoise": listed(self.onoise),
            "inoise": listed(self.inoise),
            "contributions": {name: listed(density) for name, density in self.contributions.items()},
            "onoise_total": self.onoise_total,
            "inoise_total": self.inoise_total,
            "contribution_totals": dict(self.contribution_totals),
        }


def noise_frequencies(variation: str, points: int, fstart: float, fstop: float) -> np.ndarray:
    """The frequencies [Hz] of ``.noise ... dec|oct|lin points fstart fstop``, stepped as ngspice 39's ``noisean.c``.

    dec and oct multiply by 10^(1/points) or 2^(1/points) from fstart; lin adds
    (fstop - fstart)/(points - 1); the sweep goes on while the frequency does
    not pass fstop by more than reltol (1e-3) of a step. One difference: a
    lin sweep of one point is fstart alone (ngspice divides by zero).

    Examples
    --------
    >>> noise_frequencies("dec", 1, 1, 100)
    array([  1.,  10., 100.])
    """
    kind = variation.lower()
    if points < 1 or fstop < fstart or (kind != "lin" and fstart <= 0) or kind not in ("dec", "oct", "lin"):
        raise CircuitError.at(None, f"cannot sweep {variation} {points} {fstart:g} {fstop:g}")
    if kind == "lin":
        if points == 1:
            return np.array([fstart])
        delta = (fstop - fstart) / (points - 1)
        tolerance = delta * _RELTOL
        count = int(math.floor((fstop + tolerance - fstart) / delta)) + 2 if delta > 0 else 1
        freqs, f = [], fstart
        while f <= fstop + tolerance and len(freqs) < count:
            freqs.append(f)
            f += delta
        return np.array(freqs)
    delta = math.exp(math.log(10.0 if kind == "dec" else 2.0) / points)
    tolerance = delta * fstop * _RELTOL
    freqs, f = [], fstart
    while f <= fstop + tolerance:
        freqs.append(f)
        f *= delta
    return np.array(freqs)


def noise(desc: Descriptor, sources: Sequence[NoiseSources], source: str, freqs) -> NoiseSpectrum:
    """The output and input-referred noise of ``desc``'s single output at ``freqs``.

    Parameters
    ----------
    desc : the circuit's descriptor, with one voltage output (its row of C picks v(out) - v(ref))
    sources : the noise generators (`netc.compiler.mna.noise.noise_sources`)
    source : the input source the input-referred noise refers to (a name in ``desc.inputs``)
    freqs : frequencies [Hz], increasing (`noise_frequencies`)

    Raises
    ------
    CircuitError
        When the equations are singular at some frequency.

    Examples
    --------
    >>> import netc
    >>> from netc.compiler.mna.assemble import assemble_mna
    >>> from netc.compiler.mna.noise import noise_sources
    >>> ckt = netc.parse("r\\nV1 1 0 AC 1\\nR1 1 2 1k\\nR2 2 0 1k\\n")
    >>> desc, index = assemble_mna(ckt, ["v(2)"])
    >>> result = noise(desc, noise_sources(index), "V1", [1.0, 10.0])
    >>> print(f"{result.onoise[0]:.4e}")  # sqrt(4 k T (R1 || R2)) at 27 C
    2.8789e-09
    """
    freqs = np.atleast_1d(np.asarray(freqs, dtype=float))
    adjoint = _adjoints(desc, 2j * np.pi * freqs)
    gain = adjoint.transfers(sp.csc_array(desc.B)[:, [list(desc.inputs).index(source)]])[:, 0]
    names = [name for group in sources for name in group.elements]
    generated = _generated(sources, adjoint, freqs)
    output = generated.sum(axis=1)
    gain_squared = np.maximum(np.abs(gain) ** 2, _MIN_GAIN)
    out_totals, in_total = _integrated(freqs, generated, 1.0 / gain_squared)
    contributions, totals = _by_element(names, generated, out_totals)
    return NoiseSpectrum(
        freq=freqs,
        onoise=np.sqrt(output),
        inoise=np.sqrt(output / gain_squared),
        contributions=contributions,
        gain=gain,
        onoise_total=math.sqrt(out_totals.sum()),
        inoise_total=math.sqrt(in_total),
        contribution_totals=dict(zip(totals, np.sqrt(list(totals.values())).tolist())),
    )


@dataclass(frozen=True, eq=False)
class _Adjoint:
    """The adjoint solutions: ``Z[k, column[i]]`` is unknown i's at frequency k.

    ``Z`` holds a column per unknown connected to the output and, last, a
    column of zeros that every other unknown maps to (their adjoint is zero).
    """

    Z: np.ndarray
    column: np.ndarray

    def transfers(self, pattern) -> np.ndarray:
        """The transfer ``z . w`` of each column w of ``pattern`` (N, k) to the output: (frequencies, k), complex.

        Each generator injects into a few rows, so the product is a few
        gathers of whole columns of Z, one per entry of the busiest column.
        """
        pattern = sp.csc_array(pattern)
        k, nnz = pattern.shape[1], pattern.nnz
        if not nnz:
            return np.zeros((self.Z.shape[0], k), dtype=complex)
        T = np.empty((self.Z.shape[0], k), dtype=complex)
        first, counts = pattern.indptr[:-1], np.diff(pattern.indptr)
        zero, slots = self.Z.shape[1] - 1, int(counts.max())
        term = np.empty_like(T) if slots > 1 else None
        for slot in range(slots):
            has = counts > slot
            entry = np.minimum(first + slot, nnz - 1)
            rows = np.where(has, self.column[pattern.indices[entry]], zero)
            gathered = T if slot == 0 else term
            np.take(self.Z, rows, axis=1, out=gathered, mode="clip")  # "clip": unbuffered; the rows are valid
            gathered *= np.where(has, pattern.data[entry], 0.0)
            if slot:
                T += term
        return T


def _generated(sources: Sequence[NoiseSources], adjoint: _Adjoint, freqs: np.ndarray) -> np.ndarray:
    """Each generator's output noise |z[r] . w|^2 S(f) [V^2/Hz]: (frequencies, generators), in the order of ``sources``."""
    count = sum(len(group.elements) for group in sources)
    generated = np.empty((freqs.size, count))
    start = 0
    for group in sources:
        k = len(group.elements)
        T = adjoint.transfers(group.pattern)
        block = generated[:, start : start + k]
        np.multiply(T.real, T.real, out=block)
        block += np.square(T.imag)
        block *= np.asarray(group.density(freqs)).T
        start += k
    return generated


def _by_element(names: list[str], generated: np.ndarray, totals: np.ndarray) -> tuple[dict, dict]:
    """Each element's density (its generators' summed) and its integrated noise [V^2], in the order of ``names``."""
    order = dict.fromkeys(names)
    if len(order) == len(names):  # one generator each: its column, made a contiguous row
        return dict(zip(names, np.ascontiguousarray(generated.T))), dict(zip(names, totals.tolist()))
    position = {name: k for k, name in enumerate(order)}
    rows = np.fromiter((position[name] for name in names), dtype=np.intp, count=len(names))
    summed = np.zeros((len(order), generated.shape[0]))
    np.add.at(summed, rows, generated.T)
    total = np.bincount(rows, weights=totals, minlength=len(order))
    return dict(zip(order, summed)), dict(zip(order, total.tolist()))


def _adjoints(desc: Descriptor, s: np.ndarray) -> _Adjoint:
    """The solutions z of (s_k E - A)^T z = c at every frequency; c is the output's row of C.

    Only the unknowns connected to the output can carry its adjoint (the
    others stay zero); ordered toward the output, as the AC analysis orders
    them (`netc.solvers.ordering`), a ladder's pencil is banded, and LAPACK's
    banded LU solves each frequency; a wide band goes to SuperLU. Each
    frequency's solution is a contiguous row of ``Z``, solved in place.
    """
    c = sp.csr_array(desc.C).toarray()[0]
    targets = np.flatnonzero(c)
    if not targets.size or not s.size:
        return _Adjoint(np.zeros((s.size, 1), dtype=complex), np.zeros(desc.size, dtype=np.intp))
    ET, AT = sp.csr_array(desc.E).T, sp.csr_array(desc.A).T
    order = toward(targets, ET, AT)
    column = np.full(desc.size, order.size, dtype=np.intp)
    column[order] = np.arange(order.size)
    pencil = permuted(order, ET, AT)
    Z = np.zeros((s.size, order.size + 1), dtype=complex)
    Z[:, :-1] = c[order]
    solutions = Z[:, :-1]
    if pencil.half == 1:  # a chain: LAPACK's tridiagonal solver (partial pivoting)
        band = pencil.banded()
        E, A = band.E.astype(complex), band.A.astype(complex)
        for k, sk in enumerate(s):
            diagonals = sk * E
            diagonals -= A
            *_, z, info = lapack.zgtsv(diagonals[0, 1:], diagonals[1], diagonals[2, :-1], solutions[k],
                                       overwrite_dl=True, overwrite_d=True, overwrite_du=True, overwrite_b=True)  # fmt: skip
            if info != 0:
                raise _singular(sk)
            solutions[k] = z  # a copy only where LAPACK could not work in place
    elif pencil.half <= _BANDED:
        band = pencil.banded()
        half = band.half
        ab_E, ab_A = lapack_band(band.E, half).astype(complex), lapack_band(band.A, half).astype(complex)
        for k, sk in enumerate(s):
            ab = sk * ab_E
            ab -= ab_A
            *_, z, info = lapack.zgbsv(half, half, ab, solutions[k], overwrite_ab=True, overwrite_b=True)
            if info != 0:
                raise _singular(sk)
            solutions[k] = z
    else:
        E, A = sp.csc_array(pencil.E, dtype=complex), sp.csc_array(pencil.A, dtype=complex)
        rhs = c[order].astype(complex)
        for k, sk in enumerate(s):
            try:
                solutions[k] = spla.splu(sk * E - A).solve(rhs)
            except RuntimeError:
                raise _singular(sk) from None
    return _Adjoint(Z, column)


def _singular(s: complex) -> CircuitError:
    return CircuitError.at(None, f"the circuit's equations are singular at {s.imag / (2 * np.pi):g} Hz",
                           "check for floating nodes or loops of voltage sources")  # fmt: skip


def _integrated(freqs: np.ndarray, densities: np.ndarray, weights: np.ndarray) -> tuple[np.ndarray, float]:
    """Each generator's noise integrated over the sweep [V^2], and all of it weighted by ``weights`` at each interval's upper end.

    ``densities`` has a row per frequency and a column per generator. The
    intervals are taken a block of rows at a time, small enough for the
    block's temporaries to stay in cache.
    """
    count = densities.shape[1]
    per_generator, weighted = np.zeros(count), 0.0
    if freqs.size < 2:
        return per_generator, weighted
    log_f = np.log(np.maximum(freqs, _MIN_LOG))
    rows = max(1, _BLOCK // max(count, 1))
    for i in range(0, freqs.size - 1, rows):
        upto = min(freqs.size, i + rows + 1)
        intervals = _intervals(freqs[i:upto], log_f[i:upto], densities[i:upto])
        per_generator += intervals.sum(axis=0)
        weighted += float(weights[i + 1 : upto] @ intervals.sum(axis=1))
    return per_generator, weighted


def _intervals(freqs: np.ndarray, log_f: np.ndarray, densities: np.ndarray) -> np.ndarray:
    """Each generator's noise integrated over each interval [V^2], as ngspice's ``Nintegrate`` does: (intervals, generators).

    Between f0 and f1 the density is taken as a f^k through both points
    (densities floored at 1e-38 for the logarithms, as ngspice floors them):
    flat (|k| < 1e-10) it is d1 (f1 - f0); for k = -1 (within 1e-10) it is
    a ln(f1/f0); else a (f1^(k+1) - f0^(k+1))/(k+1) = (d1 f1 - d0 f0)/(k+1).
    The input-referred integral of ngspice scales each interval by the
    inverse gain at its upper end, which multiplies this one.
    """
    floored = np.maximum(densities, _MIN_LOG)
    logs = np.log(floored)
    log_step = np.diff(log_f)[:, None]
    exponent = logs[1:] - logs[:-1]
    exponent /= log_step
    ratio = exponent + 1.0
    curved = floored[1:] * freqs[1:, None]
    curved -= floored[:-1] * freqs[:-1, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        curved /= ratio
    near_log = np.abs(ratio, out=ratio) < _LOG_FORM
    if near_log.any():
        rows, cols = np.nonzero(near_log)
        a = np.exp(logs[rows + 1, cols] - exponent[rows, cols] * log_f[rows + 1])
        curved[rows, cols] = a * log_step[rows, 0]
    flat = np.abs(exponent, out=exponent) < _FLAT
    if flat.any():
        np.copyto(curved, densities[1:] * np.diff(freqs)[:, None], where=flat)
    return curved
