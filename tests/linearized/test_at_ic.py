"""``--at ic``: the Taylor model at a state that is no equilibrium, its affine term and the Teixeira-Zak model.

The lecture notes' example (002, Exemplo 1.10): the inverted pendulum on a cart
at x0 = (88 degrees, 0), u0 = 0, written as an analog computer. With
den(x1) = 4l/3 - a m l cos^2 x1 and f2 = (g sin x1 - a m l x2^2 sin(2 x1)/2 - a cos(x1) u)/den:

- f(x0, u0) = (0, g sin x1/den),
- A = [[0, 1], [df2/dx1, 0]] with df2/dx1 = g cos x1/den - g sin x1 (2 a m l cos x1 sin x1)/den^2
  (df2/dx2 = -a m l x2 sin(2 x1)/den = 0 at x2 = 0), B = [[0], [-a cos x1/den]],
- Teixeira-Zak: a_2 = grad f2 + (f2 - x0 . grad f2)/|x0|^2 x0 = (f2/x1, 0), a_1 = (0, 1): the notes'
  2g/(pi (4l/3 - a m l phi)) with sin x1 ~ 1 and x1 ~ pi/2 (their phi is cos^2 x1, and their 4.24 a misprint).
"""

import json
import math

import numpy as np
import pytest

import netc
from netc.cli import main
from netc.compiler.linearize import NOTE_IC

G, M, MC, L = 9.8, 2.0, 8.0, 0.5
A_ = 1 / (M + MC)
X1 = 88 * math.pi / 180

DECK = f"""inverted pendulum at 88 degrees
.param g={G} m={M} mc={MC} l={L} a={{1/(m+mc)}}
C1 th 0 1
B1 0 th I={{v(w)}}
C2 w 0 1
B2 0 w I={{(g*sin(v(th)) - a*m*l*v(w)*v(w)*sin(2*v(th))/2 - a*cos(v(th))*v(u)) / (4*l/3 - a*m*l*cos(v(th))**2)}}
VU u 0 DC 0 AC 1
.ic v(th)={{88*pi/180}} v(w)=0
"""


def closed_form():
    den = 4 * L / 3 - A_ * M * L * math.cos(X1) ** 2
    f2 = G * math.sin(X1) / den
    df2 = G * math.cos(X1) / den - G * math.sin(X1) * (2 * A_ * M * L * math.cos(X1) * math.sin(X1)) / den**2
    return den, f2, df2


def test_the_taylor_model_and_its_affine_term_at_the_ic_state():
    den, f2, df2 = closed_form()
    model = netc.compile(netc.compilation(netc.parse(DECK), at="ic"))
    assert model.states == ("v_C1", "v_C2") and model.inputs == ("VU",)
    np.testing.assert_allclose(model.A, [[0, 1], [df2, 0]], rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(model.B, [[0], [-A_ * math.cos(X1) / den]], rtol=1e-12, atol=1e-16)
    np.testing.assert_allclose(model.affine, [0, f2], rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(model.state_at, [X1, 0], rtol=1e-12, atol=1e-14)
    assert NOTE_IC in model.notes


def test_the_teixeira_zak_model_is_the_notes_and_exact_at_x0():
    den, f2, _ = closed_form()
    model = netc.compile(netc.compilation(netc.parse(DECK), at="ic"))
    np.testing.assert_allclose(model.teixeira_zak_A, [[0, 1], [f2 / X1, 0]], rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(model.teixeira_zak_A @ model.state_at, model.affine, rtol=1e-12, atol=1e-14)
    assert f2 / X1 == pytest.approx(9.5669, abs=1e-4)  # the notes' 2g/(pi (4l/3 - a m l phi)) = 9.41 approximates it


def test_compile_at_ic_reports_it(tmp_path, capsys):
    path = tmp_path / "p.cir"
    path.write_text(DECK)
    assert main(["compile", str(path), "--at", "ic", "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    _, f2, _ = closed_form()
    assert data["at"] == "ic" and data["affine"] == pytest.approx([0.0, f2], rel=1e-12)
    assert data["teixeira_zak"]["A"][1][0] == pytest.approx(f2 / X1, rel=1e-12)
    assert data["inputs"] == ["VU"]
    assert main(["compile", str(path), "--at", "ic"]) == 0
    assert "Teixeira-Zak" in capsys.readouterr().out


def test_at_ic_without_an_initial_state_is_a_clear_error(tmp_path, capsys):
    path = tmp_path / "p.cir"
    path.write_text(DECK.replace(".ic v(th)={88*pi/180} v(w)=0\n", ""))
    assert main(["compile", str(path), "--at", "ic"]) == 1
    err = capsys.readouterr().err
    assert "the netlist gives no initial state" in err and "Traceback" not in err


def test_at_an_equilibrium_the_affine_term_vanishes_and_teixeira_zak_is_taylor():
    model = netc.compile(netc.compilation(netc.parse(DECK.replace("{88*pi/180}", "0")), at="ic"))
    np.testing.assert_allclose(model.affine, [0, 0], atol=1e-15)
    np.testing.assert_allclose(model.teixeira_zak_A, model.A, atol=1e-15)
