"""The sinusoidal steady state of SIN inputs, split off a transient so that its steps follow the rest alone.

A SIN input is u(t) = vo + va sin(phi) up to its delay td and
vo + va e^(-theta (t - td)) sin(omega (t - td) + phi) after it. Its
sinusoid, Im(a e^(s (t - td))) with a = va e^(j phi) and s = j omega - theta,
drives a linear circuit E x' = A x + B u to the particular response
x_p(t) = Im(X e^(s (t - td))), where (s E - A) X = b a (b the input's
column of B): one complex solve, exact. So from any time t_s > td on,
x = z + x_p, where z solves the same equations with the input less the
sinusoid, from z(t_s) = x(t_s) - x_p(t_s), which satisfies the algebraic
equations as x does. On a circuit whose free response dies out, z does
too: the steps follow z, and once the start has died out they grow to the
largest step, where the steps of x would resolve every period of the
sinusoid to the end of the run. x_p being exact, the error in x is the
error in z; the scales the steps' errors are held to follow x = z + x_p
(``netc.solvers.implicit``).

The split waits (t_s) until every unknown has once reached half its
steady amplitude |X_i| (or the steady amplitude is negligible): before,
z would hold -x_p where the response has not arrived yet (ahead of a wave
on a line), a sinusoid that its steps would have to resolve to cancel
x_p there, at tolerances set by the circuit's scale rather than by that
small steady amplitude. After, z is never much larger than x anywhere.

A sinusoid is not split at all where the split cannot be trusted: at zero
frequency, where s E - A is singular (s is a pole), and near a lightly
damped resonance, where X exceeds _RESONANT times the circuit's DC scale
(or the wave's own peak) and z and x_p, both far larger than x, would cancel.
"""

from __future__ import annotations

import cmath
import math

import numpy as np
import scipy.sparse as sp

from .factor import Factorizations
from .ordering import Ordered
from .waveforms import SineWave, SourceSignals

__all__ = ["SteadySines"]

#: a sinusoid whose steady state exceeds this multiple of the circuit's DC scale stays in the input
_RESONANT = 1e3
#: a sinusoid is split off once every unknown has reached this fraction of its steady amplitude
_FILLED = 0.5


class SteadySines:
    """The steady states x_p = Im(X e^(s (t - td))) of the sinusoids of a transient's SIN inputs.

    Parameters
    ----------
    sources : (K,) the input each sinusoid is part of
    amplitudes : (K,) complex a = va e^(j phi)
    starts : (K,) each sinusoid's delay td [s]
    rates : (K,) complex s = j omega - theta [1/s]
    states : (K, n) complex X, over the pencil's unknowns
    responses : (K, p) complex (C + s F) X, the outputs' share of each steady state (the
        inputs' own share, D u, is read with the inputs)
    """

    def __init__(self, sources, amplitudes, starts, rates, states, responses):
        self.sources, self.amplitudes = np.asarray(sources, dtype=int), np.asarray(amplitudes, dtype=complex)
        self.starts, self.rates = np.asarray(starts, dtype=float), np.asarray(rates, dtype=complex)
        self.states, self.responses = np.asarray(states), np.asarray(responses)

    @classmethod
    def split(
        cls, pencil: Ordered, B: sp.csr_array, outputs, signals: SourceSignals, *, scale: float
    ) -> SteadySines | None:
        """The steady states of the sinusoids of ``signals`` that can be split off, or None when none can.

        Parameters
        ----------
        pencil : E and A, ordered
        B : (n, m) input matrix in the pencil's row order
        outputs : (C, F, D) over the same unknowns
        signals : the inputs
        scale : the circuit's DC scale, the largest |x| of its DC response at the inputs' largest values
            (at least each wave's own peak, |vo| + |va|, is taken)
        """
        C, F, _ = outputs
        found = []
        factors = None
        for k, wave in enumerate(signals.waves):
            if not isinstance(wave, SineWave) or wave.freq <= 0 or wave.va == 0:
                continue
            s = complex(-wave.theta, 2.0 * math.pi * wave.freq)
            amplitude = wave.va * cmath.exp(1j * wave.phase)
            factors = factors or Factorizations(pencil, keep=1)
            try:  # (s E - A) X = b a as (E - A / s) X = b a / s
                X = factors.solver(1.0 / s)(sp.csc_array(B[:, [k]]).toarray().ravel() * (amplitude / s))
            except ZeroDivisionError:
                continue
            bound = _RESONANT * max(scale, abs(wave.vo) + abs(wave.va))  # the samples may miss the peaks
            if not np.all(np.isfinite(X)) or np.abs(X).max(initial=0.0) > bound:
                continue
            found.append((k, amplitude, wave.td, s, X, C @ X + s * (F @ X)))
        return cls(*(np.array(column) for column in zip(*found))) if found else None

    def ready(self, on: np.ndarray, peak: np.ndarray, t: float, negligible: float) -> np.ndarray:
        """The sinusoids not yet ``on`` that may be split off at t: started before it, and every unknown's
        largest |x| so far (``peak``) at least _FILLED of its steady amplitude, where that is not negligible."""
        ready = ~on & (self.starts < t)
        for k in np.flatnonzero(ready):
            wanted = _FILLED * np.abs(self.states[k])
            ready[k] = bool(np.all((peak >= wanted) | (wanted <= negligible)))
        return ready

    def inputs(self, on: np.ndarray, t: float, m: int) -> np.ndarray:
        """The sinusoids ``on`` (a mask) at time t, summed into their inputs (m of them)."""
        u = np.zeros(m)
        np.add.at(u, self.sources[on], (self.amplitudes[on] * np.exp(self.rates[on] * (t - self.starts[on]))).imag)
        return u

    def state(self, on: np.ndarray, t: float, m: int) -> np.ndarray:
        """x_p at time t on the first m unknowns, summed over the sinusoids ``on``."""
        phases = np.exp(self.rates[on] * (t - self.starts[on]))
        return (phases @ self.states[on, :m]).imag

    def outputs(self, on: np.ndarray, times: np.ndarray) -> np.ndarray:
        """The steady states' share of the outputs at ``times``, (outputs, times), summed over those ``on``."""
        phases = np.exp(self.rates[on, None] * (times[None, :] - self.starts[on, None]))
        return (self.responses[on].T @ phases).imag
