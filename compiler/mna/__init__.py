"""MNA assembly: a circuit's unknowns, the element stamps and the sparse descriptor  E x' = A x + B u,  y = C x + F x' + D u.

The unknowns are the non-ground node voltages, then the currents of
inductors, voltage sources, E, H and op-amp outputs, in netlist order
(``unknowns``); each element kind has one stamp (``stamps``); ``assemble``
adds them into the ``Descriptor``, with output rows from ``outputs``.

References
----------
C.-W. Ho, A. E. Ruehli and P. A. Brennan, "The modified nodal approach to
network analysis", IEEE Trans. Circuits and Systems 22(6), 1975.
"""
