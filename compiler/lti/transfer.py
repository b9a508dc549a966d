"""Transfer functions H(s) = gain * prod(s - z) / prod(s - p): poles, zeros, gain and what they say.

Poles are the eigenvalues of a minimal realization, zeros come from the
orthogonal deflation of the system pencil (``netc.compiler.lti.zeros``), and the gain
from one evaluation of the exact model: never from polynomial coefficients
of ss2tf, which invent zeros and lose accuracy. Polynomials are in
descending powers of s with a monic denominator.
"""

from __future__ import annotations

import numpy as np

from netc.compiler.report.terms import number

from .roots import group_roots, polynomial_from_roots, tidy_roots
from .signals import NamedSignals

__all__ = ["TransferFunction", "TransferFunctions"]


class TransferFunction:
    """H(s) = gain * prod(s - zeros) / prod(s - poles), for one input and one output.

    Parameters
    ----------
    zeros, poles : finite zeros and poles (complex, conjugate pairs)
    gain : the leading coefficient of the numerator (the denominator is monic); with
        ``log_gain`` (its natural logarithm's magnitude) only its sign is read, for
        high-order functions whose gain does not fit a float (it is then inf)
    input, output : the names of the input source and output signal
    modes : eigenvalues of the whole model (hidden modes included), for the
        asymptotic stability of the system; defaults to the poles
    symbol : the letter shown for the function (H, Z for an impedance, Y for an admittance)

    Attributes
    ----------
    num, den : coefficients in descending powers of s (den monic), from the roots and the
        gain (``roots.polynomial_from_roots``); every polynomial netc derives from a
        model's input-output pair (the ODE, the canonical forms) is these
    """

    def __init__(
        self, zeros, poles, gain: float, *, input: str = "", output: str = "", modes=None, symbol: str = "H",
        log_gain: float | None = None,
    ):  # fmt: skip
        self.zeros = tidy_roots(np.asarray(zeros, dtype=complex))
        self.poles = tidy_roots(np.asarray(poles, dtype=complex))
        if log_gain is not None:  # gain = sign(gain) * exp(log_gain), which may not fit a float
            gain = np.sign(gain) * np.exp(min(log_gain, 709.0)) if log_gain < 709.0 else np.sign(gain) * np.inf
        self._log_gain = np.log(abs(gain)) if log_gain is None and gain != 0 else log_gain
        self.gain = float(gain)
        self.input = input
        self.output = output
        self.symbol = symbol
        self.modes = self.poles if modes is None else tidy_roots(np.asarray(modes, dtype=complex))
        if self.gain == 0:
            self.zeros = np.zeros(0, complex)

    @property
    def num(self) -> np.ndarray:
        return polynomial_from_roots(self.zeros, self.gain)

    @property
    def den(self) -> np.ndarray:
        return polynomial_from_roots(self.poles)

    def __call__(self, s):
        """H evaluated at complex s (scalar or array), through logarithms so that high orders cannot overflow."""
        s = np.asarray(s, dtype=complex)
        if self.gain == 0:
            return np.zeros(s.shape, dtype=complex)
        with np.errstate(divide="ignore"):
            log = np.full(s.shape, self._log_gain + (0j if self.gain > 0 else 1j * np.pi))
            for z in self.zeros:
                log = log + np.log(s - z)
            for p in self.poles:
                log = log - np.log(s - p)
        return np.exp(log)

    @property
    def relative_degree(self) -> int:
        """Number of poles minus number of zeros (negative when H is improper)."""
        return self.poles.size - self.zeros.size if self.gain else 0

    @property
    def is_proper(self) -> bool:
        return self.relative_degree >= 0

    @property
    def dc_gain(self) -> float | None:
        """H(0), or None when H has a pole at s = 0 (an integrator)."""
        if np.any(self.poles == 0):
            return None
        return float(np.real(self(0.0)))

    def stability(self) -> dict[str, object]:
        """Asymptotic stability of the modes and BIBO stability of H, as the lecture notes define them.

        Asymptotic: ``"stable"`` when every mode has Re < 0, ``"marginally stable"``
        when the ones on the imaginary axis are simple, ``"unstable"`` otherwise.
        BIBO: H proper and every pole with Re < 0.
        """
        tol = 1e-9
        groups = group_roots(self.modes)
        on_axis = [(r, k) for r, k in groups if abs(r.real) <= tol * max(abs(r), 1.0)]
        right = [r for r, _ in groups if r.real > tol * max(abs(r), 1.0)]
        if right or any(k > 1 for _, k in on_axis):
            asymptotic = "unstable"
        elif on_axis:
            asymptotic = "marginally stable"
        else:
            asymptotic = "stable"
        bibo = self.is_proper and all(p.real < -tol * max(abs(p), 1.0) for p in self.poles)
        return {"asymptotic": asymptotic, "bibo": bool(bibo), "imaginary_axis": [(r, k) for r, k in on_axis]}

    def second_order(self) -> dict[str, float] | None:
        """tau for a first-order H, (wn, zeta) for a second-order one; None otherwise."""
        den = self.den
        if den.size == 2 and den[1] != 0:
            return {"time_constant": float(1.0 / den[1])}
        if den.size == 3 and den[2] > 0:
            wn = float(np.sqrt(den[2]))
            return {"natural_frequency": wn, "damping_ratio": float(den[1] / (2.0 * wn))}
        return None

    def to_json(self) -> dict:
        """The ``tf`` JSON entry of DESIGN.md."""
        pairs = lambda roots: [[float(r.real) + 0.0, float(r.imag) + 0.0] for r in roots]  # noqa: E731
        return {
            "input": self.input,
            "output": self.output,
            "num": self.num.tolist(),
            "den": self.den.tolist(),
            "zeros": pairs(self.zeros),
            "poles": pairs(self.poles),
            "gain": self.gain,
        }

    def to_scipy(self):
        """A ``scipy.signal.ZerosPolesGain``; scipy cannot hold an improper H, so that raises ValueError."""
        import scipy.signal

        if not self.is_proper:
            raise ValueError(f"{self.output}/{self.input} is improper; scipy.signal LTI systems must be proper")
        return scipy.signal.ZerosPolesGain(self.zeros, self.poles, self.gain)

    def to_control(self):
        """A python-control ``TransferFunction`` with the input and output names, named ``OUTPUT/INPUT`` (``H``)."""
        import control

        from netc.compiler.exporters.names import control_name, control_system_name

        name = f"{self.output}/{self.input}" if self.input and self.output else self.symbol
        return control.tf(
            self.num,
            self.den,
            inputs=[control_name(self.input or "u")],
            outputs=[control_name(self.output or "y")],
            name=control_system_name(name),
        )

    def _repr_latex_(self) -> str:
        from netc.compiler.exporters.latex import transfer_latex

        return transfer_latex(self)

    def __repr__(self) -> str:
        return f"<TransferFunction {self.output}/{self.input}: {self.zeros.size} zeros, {self.poles.size} poles, gain {number(self.gain)}>"


class TransferFunctions(NamedSignals, list):
    """The transfer functions of a system, one per (input, output) pair, inputs outermost.

    A list of ``TransferFunction`` that knows its signals' names
    (``inputs``, ``outputs``, ``find_input``... of ``NamedSignals``).

    Parameters
    ----------
    functions : the functions, for each input every output in turn
    inputs, outputs : the names, in that order
    diagnostics : the warnings of the compilation behind them

    Examples
    --------
    >>> hs = TransferFunctions(
    ...     [TransferFunction([], [-1], 1.0, input="V1", output=y) for y in ("v(1)", "v(2)")],
    ...     inputs=["V1"],
    ...     outputs=["v(1)", "v(2)"],
    ... )
    >>> len(hs), hs.get("v1", "v(2)").output, hs.find_output("v(3)")
    (2, 'v(2)', None)
    """

    def __init__(self, functions=(), *, inputs=(), outputs=(), diagnostics=()):
        list.__init__(self, functions)
        self.inputs = tuple(inputs)
        self.outputs = tuple(outputs)
        self.diagnostics = tuple(diagnostics)
        if len(self) != len(self.inputs) * len(self.outputs):
            raise ValueError(f"{len(self)} functions for {len(self.inputs)} inputs and {len(self.outputs)} outputs")

    def get(self, input: str, output: str) -> TransferFunction:
        """The function from ``input`` to ``output`` (names, any case); CircuitError for an unknown name."""
        return self[self.pick("input", input) * len(self.outputs) + self.pick("output", output)]
