"""ngspice's ``.sens``: the derivative of one output with respect to every element value, DC or over an AC sweep.

The adjoint method: one transposed solve per frequency gives every
derivative at once. With M = sE - A (s = 0 for DC), X = M^-1 B U and
Y = (C + sF) X + D U, the adjoint z solves M^T z = (C + sF)^T for the output
row, and an element value p moves the output by

    dY/dp = (dC + s dF) X + dD U + z^T ((dA - s dE) X + dB U),

exactly, with the matrix derivatives of `netc.compiler.mna.parameters`. A
source's value moves the output by its column of the transfer: for DC its
DC value (``V1``, ``I1``), for AC its AC magnitude (``V1.acmag``, with the
phase it has). DC sensitivities use each source's DC value and capacitors
open, inductors shorted; AC ones the sources' AC phasors, as ngspice's
``.sens`` and ``.sens ... ac`` do.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp

from netc.compiler.mna.descriptor import Descriptor
from netc.compiler.mna.parameters import MatrixDerivatives
from netc.netlist.diagnostics import CircuitError

__all__ = ["SensitivityResult", "sensitivities"]


@dataclass(frozen=True)
class SensitivityResult:
    """d(output)/d(value) for every element: floats for DC (``freq`` None), complex arrays over ``freq`` [Hz] for AC.

    Keys are element names (``R1``: per ohm, ``C1``: per farad, ``E1``: per
    unit of gain, ``V1``/``I1``: per volt or ampere of the DC value); an AC
    result adds ``V1.acmag`` per unit of a source's AC magnitude.
    """

    output: str
    sensitivities: dict[str, float | np.ndarray]
    freq: np.ndarray | None = None

    def to_json(self) -> dict:
        """``{"output", "sensitivities": {ELEMENT: float}}``, or for AC ``{"output", "freq", "sensitivities": {ELEMENT: [[re, im], ...]}}``."""
        if self.freq is None:
            return {"output": self.output, "sensitivities": {k: float(v) for k, v in self.sensitivities.items()}}
        pairs = {k: [[float(z.real) + 0.0, float(z.imag) + 0.0] for z in v] for k, v in self.sensitivities.items()}
        return {"output": self.output, "freq": self.freq.tolist(), "sensitivities": pairs}


def sensitivities(desc: Descriptor, derivatives: Sequence[MatrixDerivatives], *, freqs=None) -> SensitivityResult:
    """The sensitivities of ``desc``'s single output: DC when ``freqs`` is None, else at ``freqs`` [Hz].

    Raises
    ------
    CircuitError
        When the equations are singular (at DC: a node with no DC path to ground).

    Examples
    --------
    >>> import netc
    >>> from netc.compiler.mna.assemble import build_descriptor
    >>> from netc.compiler.mna.parameters import descriptor_derivatives
    >>> ckt = netc.parse("div\\nV1 1 0 2\\nR1 1 2 1k\\nR2 2 0 3k\\n")
    >>> result = sensitivities(build_descriptor(ckt, ["v(2)"]), descriptor_derivatives(ckt, ["v(2)"]))
    >>> {name: f"{d:.6g}" for name, d in result.sensitivities.items()}
    {'R1': '-0.000375', 'R2': '0.000125', 'V1': '0.75'}
    """
    M = {name: sp.csr_array(getattr(desc, name)).toarray() for name in "EABCFD"}
    output = desc.outputs[0]
    if freqs is None:
        values = _at(M, derivatives, desc, 0.0, desc.dc_inputs().astype(complex), ac=False)
        return SensitivityResult(output, {k: float(v.real) for k, v in values.items()})
    freqs = np.atleast_1d(np.asarray(freqs, dtype=float))
    columns = [_at(M, derivatives, desc, 2j * np.pi * f, desc.ac_inputs(), ac=True) for f in freqs]
    names = list(columns[0]) if columns else []
    return SensitivityResult(output, {k: np.array([c[k] for c in columns]) for k in names}, freqs)


def _at(M, derivatives, desc: Descriptor, s: complex, U: np.ndarray, *, ac: bool) -> dict[str, complex]:
    """Every sensitivity of output row 0 at one value of s."""
    pencil = s * M["E"] - M["A"]
    try:
        lu = la.lu_factor(pencil, check_finite=False)
    except la.LinAlgError:
        lu = None
    scale = max(np.abs(pencil).max(initial=0.0), 1.0)
    if lu is None or np.min(np.abs(np.diag(lu[0])), initial=np.inf) <= 1e-14 * scale:
        where = "at DC" if s == 0 else f"at {s.imag / (2 * np.pi):g} Hz"
        raise CircuitError.at(None, f"the circuit's equations are singular {where}, so .sens has no answer",
                              "give every node a DC path to ground") from None  # fmt: skip
    row = M["C"][0] + s * M["F"][0]
    X = la.lu_solve(lu, M["B"] @ U)
    z = la.lu_solve(lu, row.astype(complex), trans=1)
    found: dict[str, complex] = {}
    for d in derivatives:
        moved = (d.C[0] + s * d.F[0]) @ X + d.D[0] @ U + z @ ((d.A - s * d.E) @ X + d.B @ U)
        found[d.element] = complex(moved)
    transfer = z @ M["B"] + M["D"][0]  # output per unit of each input
    for j, source in enumerate(desc.inputs):
        if ac:
            found[source] = 0j
            phasor = U[j] / abs(U[j]) if U[j] != 0 else 1.0
            found[f"{source}.acmag"] = complex(transfer[j] * phasor)
        else:
            found[source] = complex(transfer[j])
    return found
