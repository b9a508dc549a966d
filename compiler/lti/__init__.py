"""Linear time-invariant models: state space, transfer functions, minimality, realizations, ODEs, discretization.

Nothing here reads a circuit: the modules take matrices or models and
return models or data (``netc.compiler.report`` renders them).
``signals`` is the named-signal base the models share, ``model`` the named
state-space model (its dual, minimal part and sub-models), ``transfer`` the
transfer function with its poles, zeros and gain, ``roots`` multiplicities
and the coefficients of roots, ``siso`` the one algorithm from a model's
input and output to H(s) (``zeros`` its deflation), ``minimal`` the
orthogonal staircases, ``controllability``/``kalman`` the hidden modes and
the Kalman decomposition, ``realization`` the canonical forms,
``similarity`` the transform between two realizations, ``ode`` the
input-output differential equation, and ``sampling``/``discretize``/
``discrete_tf`` the discrete-time models.
"""
