"""Symbolic answers: H(s), Z(s), A, B, C, D and time responses in the element symbols (python-flint, SymPy).

The symbolic MNA (``stamps``) has the numeric one's unknowns and signs, with
polynomial entries over ``ZZ[s, symbols]`` (``symbols``: a resistor enters as
its conductance, a coupled inductor as the square of its root; ``meanings``:
what each generator stands for; ``quotients``: ``.param`` values), on
FLINT's multivariate polynomials (``ring``). Exact
fraction-free elimination (``elimination``) gives every transfer function
and every state-space entry; past a size budget the same elimination runs
on unexpanded expressions (``nested``). Results are cancelled, written back
in R, L and C, collected in powers of s and normalized to time-constant form
(``rational``), and every one is checked at the circuit's values before it
is returned (``check``): a function of s against a direct solve of the
numeric MNA equations (``netc.compiler.mna``'s stamps, dense, numpy), a
state-space entry against the numeric model. The state equations use
the numeric model's states and eliminations (``model``); ``factors`` gives
tau, omega_n, zeta and Q (written as SymPy writes them by ``products``),
``closed_form`` the responses in time.

Nothing outside this package imports SymPy or python-flint: the numeric
path never loads them. Inside, an expanded H(s), its LaTeX (``tex``, for
the shapes it knows) and its factors' tau, omega_n, zeta and Q are built,
checked and written on python-flint and numpy alone, without SciPy;
SymPy is imported where SymPy objects are asked for (``.expr``, other LaTeX,
``nested``, ``model``, ``ode``, ``closed_form``, ``.param`` values through
functions, ``parameters``, and the few factors ``products`` does not write),
its symbols s and t in ``laplace``.
"""
