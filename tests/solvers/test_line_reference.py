"""The sparse transient of busy lines against their exact response (``tests.support.uniform_line``).

The reference is the line's chain matrix in s, inverted by a Fourier
series: independent of every time stepper, and checked here against a
dense matrix exponential of a short line built by hand.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.signal

import netc
from bench.shapes import busy_line, line_delay
from netc.compiler import build_descriptor
from netc.solvers.transient import transient
from tests.support.uniform_line import line_response, line_transfer, pulse_source, sine_source

Z0 = float(f"{(1e-6 / 1e-9) ** 0.5:.6g}")  # busy_line's source and load, as its cards write them


def exact(sections: int, r: float, nodes: list[int], source, dt: float, points: int, top: float) -> np.ndarray:
    """The line's response at ``nodes`` (rows) on t = j dt, summed up to ``top`` [Hz]: ``source`` is (U(s), u(t)).

    The sum's truncation shows at n0 only (past it the line is a low-pass), as 1/top^2: 1.3e-6 of full scale
    at 2 GHz, 1e-7 at 8 GHz.
    """
    at_infinity = np.array([1.0 if k == 0 else 0.0 for k in nodes])  # n0's only path onward is an inductor

    def transfer(s):
        return line_transfer(s, sections, nodes, r=r, l=1e-6, c=1e-9, rs=Z0, rload=Z0)

    span = 4 * dt * (points - 1)
    return line_response(transfer, at_infinity, source, dt, points, span=span, top=2 * np.pi * top)


def pulse(tr: float, pw: float, per: float, stop: float):
    """PULSE(0 1 0 tr tr pw per) over the Fourier series' whole period (8 stop) and past it."""
    return pulse_source(1.0, tr, pw, tr, per, int(8 * stop / per) + 2)


def state_space(sections: int, r: float, l: float = 1e-6, c: float = 1e-9):  # noqa: E741
    """The line's x' = A x + B u by hand: x = (i_L0, v(n1), i_L1, v(n2), ...), v(n0) = u - Z0 i_L0."""
    size = 2 * sections
    A, B = np.zeros((size, size)), np.zeros((size, 1))
    for k in range(sections):
        i, v = 2 * k, 2 * k + 1  # i_Lk, v(n(k+1))
        A[i, v] = -1 / l
        A[i, i] = -r / l
        if k == 0:
            A[i, i] -= Z0 / l
            B[i, 0] = 1 / l
        else:
            A[i, v - 2] = 1 / l
        A[v, i] = 1 / c
        if k + 1 < sections:
            A[v, i + 2] = -1 / c
        else:
            A[v, v] = -1 / (Z0 * c)
    return A, B


@pytest.mark.parametrize("kind", ["PULSE", "SIN"])
def test_the_chain_matrix_reference_is_a_dense_matrix_exponential_of_a_short_line(kind):
    sections, r, nodes = 20, 6.0, [0, 10, 20]
    stop, fine, every = 6e-6, 2.5e-10, 20  # exact hold on 0.25 ns (the pulse's corners on it), read every 5 ns
    A, B = state_space(sections, r)
    C = np.zeros((3, 2 * sections))
    D = np.array([[1.0], [0.0], [0.0]])
    C[0, 0] = -Z0
    C[1, 2 * 10 - 1] = C[2, 2 * 20 - 1] = 1
    t = fine * np.arange(int(round(stop / fine)) + 1)
    source = pulse(2e-9, 1e-6, 2e-6, stop) if kind == "PULSE" else sine_source(1.0, 2e6)
    _, y, _ = scipy.signal.lsim((A, B, C, D), source[1](t), t, interp=True)
    expected = exact(sections, r, nodes, source, fine * every, t[::every].size, 8e9)
    for row in range(3):
        got = y[::every, row]
        assert np.abs(got - expected[row]).max() <= 1e-6 * np.abs(got).max()


@pytest.mark.parametrize("per", [7e-6, 3.002e-6], ids=["train", "cut short"])
def test_a_pulse_train_on_a_busy_lossy_line_is_within_2e_3_of_each_probe_s_full_scale(per):
    # regression: the limits of a 2 ns edge at 49 us differ by 2e-12 of its amplitude from rounding of the wrapped
    # time, which the steps took for a jump and crossed by uncontrolled backward Euler steps: the driven end was
    # 7.6e-3 of its full scale off (the far ends 1.8e-4 and 1.2e-4), now 6e-6; a period of 3.002 us cuts each
    # pulse short, a true jump back to 0, after which the restart's backward Euler step, unchecked, was 2.7e-2 of
    # the driven end's full scale off, now 1e-4
    sections, r, nodes = 200, 6.0, [0, 100, 200]
    stop = 10 * line_delay(sections)
    probes = [f"v(n{k})" for k in nodes]
    text = busy_line(sections, r=r, source=f"DC 0 PULSE(0 1 0 2n 2n 3u {per!r})")
    ours = transient(build_descriptor(netc.parse(text), outputs=probes), tstep=stop / 1000, tstop=stop)[1]
    expected = exact(sections, r, nodes, pulse(2e-9, 3e-6, per, stop), stop / 1000, 1001, 2e9)
    for row, probe in enumerate(probes):
        assert np.abs(ours[probe] - expected[row]).max() <= 2e-3 * np.abs(expected[row]).max()
