"""Symbolic answers: H(s), Z(s), A, B, C, D and time responses in the element symbols (needs SymPy).

The symbolic MNA (``stamps``) has the numeric one's unknowns and signs, with
polynomial entries over ``ZZ[s, symbols]`` (``symbols``: a resistor enters as
its conductance, a coupled inductor as the square of its root). Exact
fraction-free elimination (``elimination``) gives every transfer function
and every state-space entry; past a size budget the same elimination runs
on unexpanded expressions (``nested``). Results are cancelled, written back
in R, L and C, collected in powers of s and normalized to time-constant form
(``rational``), and every one is checked against the numeric model at the
circuit's values before it is returned (``check``). The state equations use
the numeric model's states and eliminations (``model``); ``factors`` gives
tau, omega_n, zeta and Q, ``closed_form`` the responses in time.

Nothing outside this package imports SymPy: the numeric path never loads it.
"""
