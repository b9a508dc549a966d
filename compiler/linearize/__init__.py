"""The small-signal model of a non-linear circuit at its operating point, as a linear circuit.

`netc.linearize` finds the DC operating point of a circuit with devices or
behavioural sources (`netc.solvers.newton`), and `linearization_at` writes
the first-order Taylor expansion of its equations there as an ordinary
linear `Circuit`
(`netc.compiler.linearize.small_signal`), so that every linear command,
exporter and solver reads it unchanged: what ngspice's ``.ac`` does inside,
made visible.

Deviation variables
-------------------
Every signal of the small-signal circuit is the deviation from the
operating point: a node voltage ``v(n)`` there is ``v(n) - V(n)_op``, a
state ``v_Q1.be`` is ``v_be - V_be,op``, an input ``V1`` is the source's
value minus its DC value. A model compiled from it is
``x' = A x + B u, y = C x + D u`` in these deviations.

What becomes what
-----------------
- The linear elements stay as they are (an ``IC=`` or ``.ic`` value becomes
  its deviation from the operating point).
- Each device's series resistances (RS, RC, RE, RD) become resistors
  ``D1.rs``, ``Q1.rc``..., between its terminal and the internal node the
  operating point names (``Q1#c``).
- Each device's small-signal conductances (``Evaluation.small_signal``: the
  exact Jacobian, with ngspice's ``.ac`` conventions) become one VCCS per
  term of its stamp in the terms ngspice loads
  (`netc.compiler.devices.stamps`), named by current branch and control
  branch: ``Q1.g_ce_be`` (gm), ``J1.g_ds_gs`` (gm), ``J1.g_ds_ds`` (gds, the
  channel's own voltage its control), ``M1.g_ds_gd`` (-gm of a reversed
  MOSFET, controlled from the drain side).
- Each charge branch with a capacitance becomes a capacitor named after the
  branch, so that its state is ``v_D1``, ``v_Q1.be``, ``v_M1.gs``...
  (`netc.compiler.devices.Topology.state_names`). A transcapacitance, a
  charge that depends on another branch's voltage (the BJT's diffusion
  charge through ``gm TF`` and the base charge), is a charge-controlled
  current ``t dv_k/dt``: a unit VCVS copies the controlling voltage onto a
  node ``Q1#be.bc`` that only a capacitor ``|t|`` loads, and a CCCS carries
  that capacitor's current into the charge branch. The capacitor is
  parallel to the VCVS, so it is never a state: the states stay those of
  the device's own charges.
- A behavioural source (B, E/G VALUE=, POLY) becomes a chain of VCVS and
  CCVS, one per control, that sums ``df/dc c`` on a node ``B1#f``; a VCVS
  (voltage source) or VCCS (current source) called ``B1`` then drives its
  nodes with that sum, so ``i(B1)`` still names its current.

``at="ic"`` expands at the state of ``.ic``/``IC=`` instead
(`netc.compiler.linearize.affine`).
"""

from .linearization import NOTE, NOTE_IC, Linearization, linearization_at

__all__ = ["Linearization", "linearization_at", "NOTE", "NOTE_IC"]
