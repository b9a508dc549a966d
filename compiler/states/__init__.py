"""State selection and reduction: which capacitor voltages and inductor currents are states, and their equations.

The candidates are every capacitor voltage and inductor current
(``candidates``); the normal tree says which topology allows as states
(``normal_tree``); capacitor loops and inductor cutsets tie the others to
them (``relations``). The reduction is sparse and linear-time where the
structure allows (``sparse_reduction``, with ``state_solve`` and ``btf``) and
dense otherwise (``reduction``, ``refinement``); ``derivatives`` removes input
derivatives by a change of state, ``initial`` gives x0, ``explain`` says why an
element is not a state, ``conditioning`` how far the equations can be trusted
and ``resolution`` which DC gains the model's doubles cannot resolve.

References
----------
P. R. Bryant, "The order of complexity of electrical networks", Proc. IEE
106C, 1959.
"""
