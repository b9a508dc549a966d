"""Linear time-invariant models: state space, transfer functions, minimality, realizations, ODEs, discretization.

Nothing here reads a circuit: the modules take matrices or models and
return models or data. ``model`` holds the named state-space model,
``transfer`` the transfer function with its poles, zeros and gain,
``siso`` the one algorithm from a model's input and output to H(s),
``minimal``/``kalman`` controllability, observability and minimal models,
``realization`` canonical forms and similarity, ``ode`` the input-output
differential equation, and ``discretize``/``discrete_tf``/``difference``
the discrete-time models.
"""
