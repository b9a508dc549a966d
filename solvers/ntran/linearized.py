"""The small-signal model of a non-linear circuit in time, beside the circuit itself: ``netc tran --linearized``.

The small-signal circuit at the DC operating point
(`netc.compiler.linearize`) is written in deviation variables, but it keeps
the independent sources as the netlist gives them. `deviation_circuit`
turns each source into its deviation from its DC value (the value the
operating point was solved at: a PULSE from ``V1`` becomes one from
``V1 - DC``, a SIN's offset drops by DC, a PWL's levels by DC), so that the
linear circuit's response is the deviation ``y - y_op`` of the linearized
model ``x' = A x + B (u - u_op)``. `operating_outputs` gives ``y_op``; the
linearized trajectory in absolute terms is their sum, comparable point by
point with the non-linear run.

Without ``uic`` both runs start from their own operating point at the
sources' t = 0 values (the non-linear one by Newton's method, the
linearized one from its linear DC solution); with ``uic`` the linearized
run starts from the ``.ic``/``IC=`` values as deviations from the operating
point, every state they do not give at its operating-point value (the
model's ``x0``, `netc.compile` on a linearized circuit).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np

from netc.compiler.linearize import Linearization
from netc.netlist import elements as el
from netc.netlist.circuit import Circuit
from netc.netlist.waveforms import Exponential, PiecewiseLinear, Pulse, Sine
from netc.solvers.waveforms import SourceSignals

from .output import Sampler

__all__ = ["deviation_circuit", "operating_outputs"]


def deviation_circuit(held: Linearization) -> Circuit:
    """The small-signal circuit of ``held`` with every independent source its deviation from its DC value."""
    circuit = held.circuit
    elements = tuple(_deviation_source(e) if isinstance(e, (el.VoltageSource, el.CurrentSource)) else e
                     for e in circuit.elements)  # fmt: skip
    return dataclasses.replace(circuit, elements=elements)


def operating_outputs(held: Linearization, outputs: Sequence[str] | None) -> dict[str, float]:
    """Each output signal (the non-linear run's, `netc.solvers.ntran.output`) at the operating point."""
    system = held.system
    sampler = Sampler(system, np.zeros(1), outputs)
    sampler.x[0] = held.x
    at = sampler.responses(SourceSignals.constant(system.u))
    return {signal: float(values[0]) for signal, values in at.items()}


def _deviation_source(source):
    """``source`` less its DC value: DC 0, the waveform shifted down by the DC value."""
    offset = float(source.dc)
    return dataclasses.replace(source, dc=0.0, waveform=_shifted(source.waveform, -offset))


def _shifted(wave, offset: float):
    """A netlist waveform plus a constant ``offset``, every other parameter as it is."""
    if wave is None or offset == 0.0:
        return wave
    if isinstance(wave, (Pulse, Exponential)):
        return dataclasses.replace(wave, v1=wave.v1 + offset, v2=wave.v2 + offset)
    if isinstance(wave, Sine):
        return dataclasses.replace(wave, vo=wave.vo + offset)
    if isinstance(wave, PiecewiseLinear):
        return dataclasses.replace(wave, values=tuple(v + offset for v in wave.values))
    raise TypeError(f"unknown waveform {type(wave).__name__}")
