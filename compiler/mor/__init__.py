"""Model-order reduction: a circuit's model with few states and a measured error.

Not to be confused with ``netc.compiler.states``, which reduces the MNA
equations to the state equations of the full model; this package makes a
smaller model that approximates the full one.

Methods
-------
``prima``
    PRIMA (Odabasioglu, Celik and Pileggi 1998): the MNA descriptor is
    projected, ``V^T E V z' = V^T A V z + V^T B u``, on an orthonormal basis
    V of the block Krylov space of ``(s0 E - A)^-1 E`` from
    ``(s0 E - A)^-1 B`` (one sparse LU per expansion point, reused at every
    step). The first q/m block moments of H at s0 are the full model's
    (q states, m inputs). s0 = 0 when the DC matrix is non-singular, else the
    lowest real shift whose pencil stays well conditioned. Over a band, a few
    points spread across it (real for RC circuits, j 2 pi f with inductors,
    the basis then holding real and imaginary parts), and more where the
    measured error is largest (``multipoint``).
    *Passivity*: with voltage-source rows negated (``system.MnaSystem``), an
    RLC circuit's pencil has ``E = E^T >= 0`` and ``A + A^T <= 0``, and the
    congruence keeps both, so the reduced model is passive at its ports
    (collocated outputs ``B^T x``: the current each voltage source delivers,
    the voltage across each current source) and stable, whatever outputs are
    asked. A circuit with controlled sources, negative elements or couplings
    that create energy has no such structure: the moments still match, but
    neither passivity nor stability is guaranteed (and the output says so).
``balanced``
    Balanced truncation (Moore 1981) by the square-root method on the compiled
    state-space model, for models of up to ``balanced.BALANCED_LIMIT`` states
    (two dense Lyapunov solves); its a-priori bound, 2 x the sum of the
    discarded Hankel singular values, holds for max |H(jw) - Hr(jw)|. Larger
    models are first reduced by PRIMA, and that model is balanced
    (``prima+balanced``; the bound then covers the balanced step only).
``auto``
    PRIMA for RLC circuits (passivity), balanced truncation for small models
    with controlled sources, ``prima+balanced`` for large ones; a model that
    is not asymptotically stable goes to PRIMA.

The error
---------
Measured, not estimated: the full model's response ``(C + sF)(sE - A)^-1 B + D``
is solved at every point of a grid (``grid``: DC, 20 log-spaced points per
decade from a tenth of the slowest pole to 100 x the dominant pole or over
the band, and points across every lightly damped resonance) by LU solves
with a step of refinement, or for large meshes by shifted block GMRES held
to a backward error of 1e-14 (``reference``); for each input/output pair the
largest |H - Hr| is reported, absolute and relative to the pair's peak |H|
on the grid. ``error`` is the largest relative one; a tolerance picks the
smallest order that meets it.

Names
-----
The reduced model's states are ``z1 .. zN``: coordinates of the reduction,
not capacitor voltages or inductor currents. For PRIMA |z|^2 / 2 is the
energy the reduced model stores; for balanced truncation the states are
balanced (both Gramians diag(sigma)). Inputs and outputs keep the circuit's
names; the reduced model starts from rest (x0 = 0).
"""

from .reduce import METHODS, reduce_order
from .result import Reduction

__all__ = ["reduce_order", "Reduction", "METHODS"]
