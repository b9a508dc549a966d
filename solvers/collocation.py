"""Outputs between the steps of a collocation method: its polynomial, read through the output maps.

A Radau IIA step from t to t + h is a collocation method: the stage values
X_i = x + Z_i at t + c_i h (c_3 = 1) and x at t are the values at its nodes
of the polynomial u of degree 3 that satisfies E u' = A u + B u(t) at the
c_i. That polynomial is the method's continuous extension: it is within
O(h^4) of the solution across the step (the stage order is 3), the order
of the embedded error estimate the step size is chosen by, so outputs
read from it at times inside a step are as accurate as that estimate
allows, and the steps need not stop at the output times. Its derivative
gives the x' that capacitor-current outputs read. A backward Euler step
(after an input jump) is read along the straight line between its ends.

References
----------
E. Hairer, G. Wanner, "Solving Ordinary Differential Equations II: Stiff
and Differential-Algebraic Problems", 2nd ed., Springer, 1996, section
IV.5 (collocation methods and their continuous extension).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

__all__ = ["Reader", "lagrange_weights", "straight_weights"]


def lagrange_weights(nodes: np.ndarray, theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Values and derivatives (in units of the step, d/dtheta) at ``theta`` of the Lagrange basis on 0 and ``nodes``.

    Returns
    -------
    values, slopes : ndarray
        (len(nodes), len(theta)): row i is the basis polynomial that is 1 at
        nodes[i] and 0 at the other nodes and at 0 (the step's start, where
        the increments vanish), and its derivative.
    """
    points = np.concatenate([[0.0], np.asarray(nodes, dtype=float)])
    degree = points.size
    coefficients = np.linalg.inv(np.vander(points, degree, increasing=True))[:, 1:]  # column i: basis of node i
    theta = np.asarray(theta, dtype=float)
    powers = theta[None, :] ** np.arange(degree)[:, None]
    derivative = np.zeros_like(powers)
    derivative[1:] = np.arange(1, degree)[:, None] * powers[:-1]
    return coefficients.T @ powers, coefficients.T @ derivative


def straight_weights(theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """`lagrange_weights` of the single node 1: the straight line of a backward Euler step."""
    theta = np.asarray(theta, dtype=float)
    return theta[None, :], np.ones((1, theta.size))


class Reader:
    """y = C x + F x' + D u from the unknowns on a prefix, through the columns that C and F read.

    Unknowns past the prefix are zero (see ``netc.solvers.implicit``).
    """

    def __init__(self, C: sp.csr_array, F: sp.csr_array, D: sp.csr_array):
        self.columns = np.union1d(sp.coo_array(C).col, sp.coo_array(F).col)
        self.C, self.F = (sp.csc_array(sp.csc_array(M)[:, self.columns]) for M in (C, F))
        self.D = sp.csr_array(D)
        self.size = self.D.shape[0]

    def gathered(self, v: np.ndarray) -> np.ndarray:
        """The read columns of ``v`` (a vector or the rows of a matrix) on a prefix, zero past it."""
        v = np.atleast_2d(v)
        inside = int(np.searchsorted(self.columns, v.shape[1]))
        out = np.zeros((v.shape[0], self.columns.size))
        out[:, :inside] = v[:, self.columns[:inside]]
        return out

    def at(self, x: np.ndarray, xdot: np.ndarray, u: np.ndarray) -> np.ndarray:
        """The outputs at one time."""
        return self.C @ self.gathered(x)[0] + self.F @ self.gathered(xdot)[0] + self.D @ u

    def along(
        self, x: np.ndarray, increments: np.ndarray, h: float, weights: tuple[np.ndarray, np.ndarray], U: np.ndarray
    ) -> np.ndarray:
        """The outputs at several times inside one step, one column each.

        Parameters
        ----------
        x : the unknowns at the step's start
        increments : (nodes, unknowns) the stage values less x
        h : the step length [s]
        weights : (values, slopes) of the basis at the times (`lagrange_weights`)
        U : (inputs, times) the inputs there
        """
        values, slopes = weights
        Z = self.gathered(increments).T
        X = self.gathered(x).T + Z @ values
        return self.C @ X + self.F @ (Z @ slopes / h) + self.D @ U
