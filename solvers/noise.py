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

from netc.compiler.mna.descriptor import Descriptor
from netc.compiler.mna.noise import NoiseSource
from netc.netlist.diagnostics import CircuitError

__all__ = ["NoiseSpectrum", "noise", "noise_frequencies"]

#: ngspice's floors: the smallest number it takes the log of, and the smallest |gain|^2
_MIN_LOG = 1e-38
_MIN_GAIN = 1e-20
#: ngspice's slopes below which a spectrum counts as flat, and k + 1 as zero (N_INTFTHRESH, N_INTUSELOG)
_FLAT = 1e-10
_LOG_FORM = 1e-10
#: ngspice's default reltol, which lets the last point pass fstop by a little
_RELTOL = 1e-3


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


def noise(desc: Descriptor, sources: Sequence[NoiseSource], source: str, freqs) -> NoiseSpectrum:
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
    c = sp.csr_array(desc.C).toarray()[0]
    b = sp.csc_array(desc.B)[:, [list(desc.inputs).index(source)]].toarray()[:, 0]
    n = desc.size
    columns = [np.full(s.rows.size, k) for k, s in enumerate(sources)]
    patterns = sp.csc_array(
        (
            np.concatenate([s.weights for s in sources] or [np.zeros(0)]),
            (
                np.concatenate([s.rows for s in sources] or [np.zeros(0, int)]),
                np.concatenate(columns or [np.zeros(0, int)]),
            ),
        ),
        shape=(n, len(sources)),
    )
    transfers = np.empty((len(sources), freqs.size), dtype=complex)
    gain = np.empty(freqs.size, dtype=complex)
    for k, z in enumerate(_adjoints(desc, c, 2j * np.pi * freqs)):
        transfers[:, k] = patterns.T @ z
        gain[k] = z @ b
    densities = np.array([s.density(freqs) for s in sources]).reshape(len(sources), freqs.size)
    generated = np.abs(transfers) ** 2 * densities
    output = generated.sum(axis=0)
    gain_squared = np.maximum(np.abs(gain) ** 2, _MIN_GAIN)
    out_total, in_total = _integrate(freqs, generated, 1.0 / gain_squared)
    contributions: dict[str, np.ndarray] = {}
    totals: dict[str, float] = {}
    for s, density, total in zip(sources, generated, out_total):
        contributions[s.element] = contributions.get(s.element, 0.0) + density
        totals[s.element] = totals.get(s.element, 0.0) + total
    return NoiseSpectrum(
        freq=freqs,
        onoise=np.sqrt(output),
        inoise=np.sqrt(output / gain_squared),
        contributions=contributions,
        gain=gain,
        onoise_total=math.sqrt(out_total.sum()),
        inoise_total=math.sqrt(in_total.sum()),
        contribution_totals={name: math.sqrt(total) for name, total in totals.items()},
    )


def _adjoints(desc: Descriptor, c: np.ndarray, s: np.ndarray):
    """z with (s E - A)^T z = c, one frequency at a time."""
    E, A = sp.csc_array(desc.E, dtype=complex), sp.csc_array(desc.A, dtype=complex)
    for sk in s:
        try:
            lu = spla.splu(sk * E - A)
        except RuntimeError:
            raise CircuitError.at(None, f"the circuit's equations are singular at {sk.imag / (2 * np.pi):g} Hz",
                                  "check for floating nodes or loops of voltage sources") from None  # fmt: skip
        yield lu.solve(c.astype(complex), trans="T")


def _integrate(freqs: np.ndarray, densities: np.ndarray, inverse_gain: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each generator's output and input-referred noise integrated over the sweep [V^2], as ngspice does."""
    if freqs.size < 2:
        return np.zeros(densities.shape[0]), np.zeros(densities.shape[0])
    log_f = np.log(np.maximum(freqs, _MIN_LOG))
    log_d = np.log(np.maximum(densities, _MIN_LOG))
    upper = (slice(None), slice(1, None))
    lower = (slice(None), slice(None, -1))
    log_gain = np.log(inverse_gain)[1:]
    out = _power_law(densities[upper], log_d[upper], log_d[lower], freqs, log_f)
    referred = _power_law(
        densities[upper] * inverse_gain[1:], log_d[upper] + log_gain, log_d[lower] + log_gain, freqs, log_f
    )
    return out.sum(axis=1), referred.sum(axis=1)


def _power_law(density, log_density, log_last, freqs, log_f) -> np.ndarray:
    """ngspice's ``Nintegrate`` over every interval: a f^k through both ends, integrated from f[i-1] to f[i]."""
    step = np.diff(freqs)
    log_step = np.diff(log_f)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        exponent = (log_density - log_last) / log_step
        a = np.exp(log_density - exponent * log_f[1:])
        k1 = exponent + 1.0
        powered = a * (np.exp(k1 * log_f[1:]) - np.exp(k1 * log_f[:-1])) / k1
        logarithmic = a * log_step
    curved = np.where(np.abs(k1) < _LOG_FORM, logarithmic, powered)
    return np.where(np.abs(exponent) < _FLAT, density * step, curved)
