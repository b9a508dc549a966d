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

    def to_json(self) -> dict:
        """``{"freq", "onoise", "inoise", "contributions", "onoise_total", "inoise_total", "contribution_totals"}``.

        Units: ``freq`` Hz; ``onoise`` V/sqrt(Hz); ``inoise`` V/sqrt(Hz)
        (A/sqrt(Hz) when the input is a current source); ``contributions`` each
        element's output noise density in V^2/Hz; ``onoise_total`` and
        ``inoise_total`` the integrated noise in V rms (A rms), as ngspice prints
        them; ``contribution_totals`` each element's integrated output noise in V rms.
        """
        return {
            "freq": self.freq.tolist(),
            "onoise": self.onoise.tolist(),
            "inoise": self.inoise.tolist(),
            "contributions": {name: density.tolist() for name, density in self.contributions.items()},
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
    Z = _adjoints(desc, 2j * np.pi * freqs)  # one column per frequency
    b = sp.csc_array(desc.B)[:, [list(desc.inputs).index(source)]].toarray()[:, 0]
    gain = b @ Z
    names = [name for group in sources for name in group.elements]
    generated = _generated(sources, Z, freqs)
    output = generated.sum(axis=0)
    gain_squared = np.maximum(np.abs(gain) ** 2, _MIN_GAIN)
    intervals = _intervals(freqs, generated)
    out_total = intervals.sum(axis=1)
    in_total = intervals @ (1.0 / gain_squared[1:]) if freqs.size > 1 else out_total
    contributions, totals = _by_element(names, generated, out_total)
    return NoiseSpectrum(
        freq=freqs,
        onoise=np.sqrt(output),
        inoise=np.sqrt(output / gain_squared),
        contributions=contributions,
        gain=gain,
        onoise_total=math.sqrt(out_total.sum()),
        inoise_total=math.sqrt(in_total.sum()),
        contribution_totals=dict(zip(totals, np.sqrt(list(totals.values())).tolist())),
    )


def _generated(sources: Sequence[NoiseSources], Z: np.ndarray, freqs: np.ndarray) -> np.ndarray:
    """Each generator's output noise |z[r] . w|^2 S(f) [V^2/Hz], a row per generator in the order of ``sources``."""
    rows = []
    for group in sources:
        rows.append(np.abs(group.pattern.T @ Z) ** 2 * group.density(freqs))
    if not rows:
        return np.zeros((0, freqs.size))
    return rows[0] if len(rows) == 1 else np.concatenate(rows)


def _by_element(names: list[str], generated: np.ndarray, totals: np.ndarray) -> tuple[dict, dict]:
    """Each element's density (its generators' summed) and its integrated noise [V^2], in the order of ``names``."""
    order = dict.fromkeys(names)
    if len(order) == len(names):  # one generator each: the rows as they are
        return dict(zip(names, generated)), dict(zip(names, totals.tolist()))
    position = {name: k for k, name in enumerate(order)}
    rows = np.fromiter((position[name] for name in names), dtype=np.intp, count=len(names))
    summed = np.zeros((len(order), generated.shape[1]))
    np.add.at(summed, rows, generated)
    total = np.bincount(rows, weights=totals, minlength=len(order))
    return dict(zip(order, summed)), dict(zip(order, total.tolist()))


def _adjoints(desc: Descriptor, s: np.ndarray) -> np.ndarray:
    """Z with (s_k E - A)^T Z[:, k] = c for every frequency; c is the output's row of C.

    Only the unknowns connected to the output can carry its adjoint (the
    others stay zero); ordered toward the output, as the AC analysis orders
    them (`netc.solvers.ordering`), a ladder's pencil is banded, and LAPACK's
    banded LU solves each frequency; a wide band goes to SuperLU.
    """
    c = sp.csr_array(desc.C).toarray()[0]
    Z = np.zeros((desc.size, s.size), dtype=complex)
    targets = np.flatnonzero(c)
    if not targets.size or not s.size:
        return Z
    ET, AT = sp.csr_array(desc.E).T, sp.csr_array(desc.A).T
    order = toward(targets, ET, AT)
    pencil = permuted(order, ET, AT)
    rhs = c[order].astype(complex)
    Zt = np.empty((s.size, order.size), dtype=complex)  # each frequency's solution, solved in place
    Zt[:] = rhs
    if pencil.half == 1:  # a chain: LAPACK's tridiagonal solver (partial pivoting)
        band = pencil.banded()
        E, A = band.E.astype(complex), band.A.astype(complex)
        for k, sk in enumerate(s):
            diagonals = sk * E
            diagonals -= A
            *_, z, info = lapack.zgtsv(diagonals[0, 1:], diagonals[1], diagonals[2, :-1], Zt[k],
                                       overwrite_dl=True, overwrite_d=True, overwrite_du=True, overwrite_b=True)  # fmt: skip
            if info != 0:
                raise _singular(sk)
            Zt[k] = z  # a copy only where LAPACK could not work in place
        Z[order] = Zt.T
        return Z
    if pencil.half <= _BANDED:
        band = pencil.banded()
        half = band.half
        ab_E, ab_A = lapack_band(band.E, half).astype(complex), lapack_band(band.A, half).astype(complex)
        for k, sk in enumerate(s):
            ab = sk * ab_E
            ab -= ab_A
            *_, z, info = lapack.zgbsv(half, half, ab, Zt[k], overwrite_ab=True, overwrite_b=True)
            if info != 0:
                raise _singular(sk)
            Zt[k] = z
        Z[order] = Zt.T
        return Z
    E, A = sp.csc_array(pencil.E, dtype=complex), sp.csc_array(pencil.A, dtype=complex)
    for k, sk in enumerate(s):
        try:
            Z[order, k] = spla.splu(sk * E - A).solve(rhs)
        except RuntimeError:
            raise _singular(sk) from None
    return Z


def _singular(s: complex) -> CircuitError:
    return CircuitError.at(None, f"the circuit's equations are singular at {s.imag / (2 * np.pi):g} Hz",
                           "check for floating nodes or loops of voltage sources")  # fmt: skip


def _intervals(freqs: np.ndarray, densities: np.ndarray) -> np.ndarray:
    """Each generator's noise integrated over each interval [V^2], as ngspice's ``Nintegrate`` does.

    Between f0 and f1 the density is taken as a f^k through both points
    (densities floored at 1e-38 for the logarithms, as ngspice floors them):
    flat (|k| < 1e-10) it is d1 (f1 - f0); for k = -1 (within 1e-10) it is
    a ln(f1/f0); else a (f1^(k+1) - f0^(k+1))/(k+1) = (d1 f1 - d0 f0)/(k+1).
    The input-referred integral of ngspice scales each interval by the
    inverse gain at its upper end, which multiplies this one.
    """
    if freqs.size < 2:
        return np.zeros((densities.shape[0], 0))
    floored = np.maximum(densities, _MIN_LOG)
    log_f = np.log(np.maximum(freqs, _MIN_LOG))
    step, log_step = np.diff(freqs), np.diff(log_f)
    upper, lower = floored[:, 1:], floored[:, :-1]
    with np.errstate(divide="ignore", invalid="ignore"):
        exponent = np.log(upper / lower) / log_step
        curved = (upper * freqs[1:] - lower * freqs[:-1]) / (exponent + 1.0)
    near_log = np.abs(exponent + 1.0) < _LOG_FORM
    if near_log.any():
        rows, cols = np.nonzero(near_log)
        a = np.exp(np.log(upper[rows, cols]) - exponent[rows, cols] * log_f[cols + 1])
        curved[rows, cols] = a * log_step[cols]
    return np.where(np.abs(exponent) < _FLAT, densities[:, 1:] * step, curved)
