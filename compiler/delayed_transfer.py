"""Transfer functions of circuits with transmission lines: a rational function times a pure delay, when it is one.

With z_g = e^{-s T_g} for each distinct line delay T_g, a circuit's transfer
function is a rational function of s and the z_g, H(s, z) (MNA with the
lines' delayed terms, `netc.compiler.mna.delays`). It is G(s) e^{-s tau},
as the notes write a delay, exactly when H(s, z) = H(s, 1) prod_g z_g^{k_g}
for whole k_g (a matched line, matched lines in cascade): then tau =
sum_g k_g T_g, and G(s) = H(s, 1) is the transfer function of the circuit
whose lines are their delay-free part, the ideal 1:1 two-port V1 = V2,
I1 = -I2 (`netc.netlist.lines.without_delays`). That is decided numerically
from H at several s and z on the unit circle, independently of s there;
where the delay does not factor out (reflections put e^{-sT} inside the
fraction) no rational form exists, and the refusal offers the Pade states.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import scipy.sparse as sp

from netc.netlist.circuit import Circuit
from netc.netlist.diagnostics import CircuitError, error
from netc.netlist.lines import TransmissionLine, without_delays

from .lti.transfer import TransferFunction, TransferFunctions
from .mna.delays import assemble_delayed

__all__ = ["DelayedTransferFunction", "delayed_transfer_functions"]

#: the agreement asked of H(s, z) = H(s, 1) prod z^k at every sample, relative to the largest |H| met
_AGREE = 1e-9


class DelayedTransferFunction(TransferFunction):
    """H(s) = G(s) e^{-s delay}: the rational G (this function's zeros, poles and gain) times a pure delay [s]."""

    def __init__(self, rational: TransferFunction, delay: float):
        super().__init__(rational.zeros, rational.poles, rational.gain, input=rational.input, output=rational.output,
                         modes=rational.modes, symbol=rational.symbol, log_gain=rational._log_gain)  # fmt: skip
        self.delay = float(delay)

    def __call__(self, s):
        s = np.asarray(s)
        return super().__call__(s) * np.exp(-s * self.delay)

    def to_json(self) -> dict:
        """The ``tf`` JSON entry, with ``"delay"``: H(s) = num/den e^{-s delay}."""
        return {**super().to_json(), "delay": self.delay}

    def __repr__(self) -> str:
        return super().__repr__()[:-1] + f", delay {self.delay:g} s>"


def delayed_transfer_functions(
    circuit: Circuit, inputs: Sequence[str] | None = None, outputs: Sequence[str] | None = None
) -> TransferFunctions:
    """Each transfer function of ``circuit`` (which has lines) as G(s) e^{-s tau}, ``DelayedTransferFunction``.

    Raises
    ------
    CircuitError
        At the first line's card when some function's delay does not factor
        out, naming the function; the hint offers ``--pade N``.
    """
    from .functions import transfer_functions

    rational = transfer_functions(without_delays(circuit), inputs=inputs, outputs=outputs)
    delayed = assemble_delayed(circuit, outputs=rational.outputs)
    desc = delayed.descriptor
    columns = [desc.inputs.index(name) for name in rational.inputs]
    tds = np.array([d.td for d in delayed.delays])
    samples = _samples(tds)
    found = []
    powers = {}
    for column in columns:
        responses = np.array([_response(delayed, column, s, z) for s, z in samples])  # (samples, outputs)
        for row in range(len(rational.outputs)):
            powers[(column, row)] = _powers(responses[:, row], samples, tds.size)
    for function in rational:
        column, row = desc.inputs.index(function.input), rational.outputs.index(function.output)
        k = powers[(column, row)]
        if k is None:
            line = next(e for e in circuit.elements if type(e) is TransmissionLine)
            raise CircuitError(error(line.span, f"{function.output}/{function.input}: the lines' delay does not factor "
                                     "out of this transfer function (reflections put e^(-s TD) inside the fraction), "
                                     "so it has no rational form G(s) e^(-s T)",
                                     "give --pade N (pade=N) for the Pade approximation of each delay; netc ac gives "
                                     "the exact response"))  # fmt: skip
        found.append(DelayedTransferFunction(function, float(np.dot(k, tds))))
    return TransferFunctions(found, inputs=rational.inputs, outputs=rational.outputs, diagnostics=rational.diagnostics)


def _samples(tds: np.ndarray) -> list[tuple[complex, np.ndarray]]:
    """Points (s, z): z = 1 and z at unrelated places of the unit circle, at three s across the lines' band."""
    scale = 1.0 / tds.min()
    rng = np.random.default_rng(20261224)  # fixed: the same decision every run
    points = []
    for s in (complex(0.11, 0.37) * scale, complex(0.05, 2.3) * scale, complex(0.3, 0.017) * scale):
        points.append((s, np.ones(tds.size)))
        points += [(s, np.exp(2j * np.pi * rng.random(tds.size))) for _ in range(3)]
    return points


def _response(delayed, column: int, s: complex, z: np.ndarray) -> np.ndarray:
    """Every output's response to input ``column`` at s, with each delay group's e^{-s T} replaced by z."""
    from scipy.sparse.linalg import splu

    desc = delayed.descriptor
    M = s * sp.csr_array(desc.E, dtype=complex) - desc.A
    for zg, d in zip(z, delayed.delays):
        M = M - zg * d.P
    b = desc.B[:, [column]].toarray().ravel().astype(complex)
    try:
        x = splu(sp.csc_array(M)).solve(b)
    except RuntimeError:  # singular at this sample: decide nothing from it
        return np.full(len(desc.outputs), np.nan, dtype=complex)
    return desc.C @ x + s * (desc.F @ x) + desc.D[:, [column]].toarray().ravel()


def _powers(values: np.ndarray, samples, groups: int) -> np.ndarray | None:
    """The whole k_g with H(s, z) = H(s, 1) prod z_g^k_g at every sample, or None when there are none."""
    if not np.all(np.isfinite(values)):
        return None
    scale = np.abs(values).max()
    if scale == 0:
        return np.zeros(groups)
    candidates = [np.array(k) for k in np.ndindex(*([5] * groups))]  # up to four line traversals per delay
    blocks = 4  # per s: z = 1, then three z
    for k in candidates:
        agrees = True
        for start in range(0, len(samples), blocks):
            base = values[start]
            for offset in range(1, blocks):
                _, z = samples[start + offset]
                if abs(values[start + offset] - base * np.prod(z**k)) > _AGREE * scale:
                    agrees = False
                    break
            if not agrees:
                break
        if agrees:
            return k
    return None
