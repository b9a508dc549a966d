"""Every exporter round-trips: npz, mat and json reload exactly, matlab/modelica/latex carry the exact numbers.

Expected values are the model's own matrices and names (an export must
reproduce what it was given, bit for bit), the frequency response computed
from them, and for the SPICE export ngspice's AC analysis of the original
netlist. Hierarchical names (``v_X1.C1``, ``i(X2.R1)``) come from ``HIER``.
"""

from __future__ import annotations

import csv
import dataclasses
import doctest
import importlib
import io
import json
import re
from pathlib import Path

import numpy as np
import pytest
import scipy.io
import scipy.sparse as sp

import netc
from netc.compiler.exporters import DESCRIPTOR_EXPORTERS, EXPORTERS, export, export_descriptor
from netc.compiler.exporters.latex import model_latex, name_latex, transfer_latex
from netc.compiler.exporters.mat import model_mat
from netc.compiler.exporters.matlab import descriptor_matlab, model_matlab
from netc.compiler.exporters.modelica import model_modelica
from netc.compiler.exporters.names import (
    control_name,
    from_control_name,
    matlab_string,
    modelica_identifier,
    modelica_identifiers,
    spice_element_name,
)
from netc.compiler.exporters.npz import model_npz
from netc.compiler.exporters.responses import responses_csv
from netc.compiler.exporters.spice import circuit_spice
from tests.support import ngspice

SAMPLES = Path(__file__).resolve().parents[2] / "samples"

#: two instances of a subcircuit with a capacitor, a sensed CCCS and an ideal op-amp;
#: coupled inductors, a current source with AC phase and a waveform, .ic on an inner node
HIER = """hierarchical stages
.subckt stage in out
R1 in mid 1k
Vs mid a 0
C1 a 0 1u
F1 a 0 Vs 0.5
Ra a n 1k
Rb n out 2k
E1 out 0 opamp 0 n
.ends
V1 1 0 DC 1 AC 1 SIN(0 1 1k)
X1 1 2 stage
X2 2 3 stage
L1 3 4 1m IC=0.1
R2 4 0 50
L2 5 0 2m
R3 5 0 1
K1 L1 L2 0.5
I1 0 3 DC 1m AC 1m 30 PULSE(0 1m 1u 1u 1u 10u)
.ic v(X1.a)=0.5
.ac dec 10 1 1e5
.tran 1u 1m
.print ac v(3) i(L1) i(X1.E1) v(X1.mid,3) i(X2.R1)
.end
"""

#: an RC ladder past compile's dense limit (1000 states): a scipy.sparse model
LADDER = "\n".join(
    ["rc ladder, 1001 sections", "V1 n0 0 DC 1 AC 1"]
    + [f"R{k} n{k - 1} n{k} 3k\nC{k} n{k} 0 7n" for k in range(1, 1002)]
    + [".print ac v(n1001) i(R1)"]
)

#: no sources: B and D have no columns
FREE = """free rc decay
C1 1 0 1u IC=3
R1 1 0 3k
.print tran v(1) i(R1)
"""

needs_ngspice = pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")


@pytest.fixture(scope="module")
def hier():
    return netc.compile(netc.parse(HIER))


@pytest.fixture(scope="module")
def ladder():
    return netc.compile(netc.parse(LADDER))


@pytest.fixture(scope="module")
def free():
    return netc.compile(netc.parse(FREE))


def _response(A, B, C, D, s: complex) -> np.ndarray:
    """C (sI - A)^-1 B + D, dense."""
    return C @ np.linalg.solve(s * np.eye(A.shape[0]) - A, B) + D


def _assert_same_matrices(model, matrices):
    for name, expected in zip("ABCD", model.dense()):
        got = matrices[name]
        got = got.toarray() if sp.issparse(got) else np.asarray(got)
        assert got.shape == expected.shape, name
        assert np.array_equal(got, expected), name


def test_hier_model_has_hierarchical_names(hier):
    assert hier.states == ("v_X1.C1", "v_X2.C1", "i_L1", "i_L2")
    assert "i(X1.E1)" in hier.outputs and "v(X1.mid,3)" in hier.outputs


def test_registry_lists_the_model_formats_and_the_descriptor_ones():
    assert {"json", "npz", "mat", "matlab", "modelica", "latex"} <= set(EXPORTERS)
    assert EXPORTERS["npz"][1] and EXPORTERS["mat"][1]
    assert not any(EXPORTERS[f][1] for f in ("json", "matlab", "modelica", "latex"))
    assert set(DESCRIPTOR_EXPORTERS) == {"json", "matlab"}


@pytest.mark.parametrize("module", ["npz", "mat", "matlab", "modelica", "latex", "spice", "responses"])
def test_docstring_examples_hold(module):
    result = doctest.testmod(importlib.import_module(f"netc.compiler.exporters.{module}"), optionflags=doctest.ELLIPSIS)
    assert result.attempted and result.failed == 0


# -- names -----------------------------------------------------------------------------


def test_control_names_write_dots_as_colons_and_back():
    assert control_name("v_X1.C1") == "v_X1:C1"
    assert control_name("v(X1.n2)") == "v(X1:n2)"
    assert from_control_name(control_name("i(X1.X2.R1)")) == "i(X1.X2.R1)"


def test_modelica_identifiers_are_valid_and_unique_in_order():
    assert modelica_identifier("v(a,b)") == "v_a_b"
    assert modelica_identifier("i(X1.R1)") == "i_X1_R1"
    assert modelica_identifier("v_X1.C1") == "v_X1_C1"
    assert modelica_identifier("v(2)") == "v_2"
    assert modelica_identifier("2nd stage") == "_2nd_stage"
    assert modelica_identifier("in") == "in_"
    assert modelica_identifiers(["v(a_b)", "v(a,b)", "v(a.b)"], taken=["plant"]) == ["v_a_b", "v_a_b_2", "v_a_b_3"]
    assert modelica_identifiers(["plant"], taken=["plant"]) == ["plant_2"]


def test_spice_names_put_the_kind_letter_before_a_flattened_name():
    assert spice_element_name("X1.R1", "R") == "R.X1.R1"
    assert spice_element_name("R1", "R") == "R1"
    assert spice_element_name("rload", "R") == "rload"
    assert spice_element_name("X1.X2.C1", "C") == "C.X1.X2.C1"


def test_matlab_strings_double_their_quotes():
    assert matlab_string("v(out)") == "'v(out)'"
    assert matlab_string("it's") == "'it''s'"


# -- json and npz ----------------------------------------------------------------------


def test_json_export_reloads_exact_matrices_and_names(hier):
    data = json.loads(export(hier, "json"))
    _assert_same_matrices(hier, data)
    for key in ("states", "inputs", "outputs"):
        assert data[key] == list(getattr(hier, key))
    assert data["x0"] == hier.x0.tolist()


def _load_npz(data: bytes):
    return np.load(io.BytesIO(data), allow_pickle=False)


def test_npz_reloads_exact_matrices_and_names_without_pickle(hier):
    archive = _load_npz(model_npz(hier))
    _assert_same_matrices(hier, archive)
    for key in "ABCD":
        assert archive[key].dtype == np.float64 and archive[key].ndim == 2
    assert tuple(archive["states"]) == hier.states == ("v_X1.C1", "v_X2.C1", "i_L1", "i_L2")
    assert tuple(archive["inputs"]) == hier.inputs
    assert tuple(archive["outputs"]) == hier.outputs
    assert archive["states"].dtype.kind == "U"
    assert np.array_equal(archive["x0"], hier.x0) and archive["x0"][0] == 0.5
    assert str(archive["title"]) == "hierarchical stages"
    assert tuple(archive["definitions"]) == hier.definitions


def test_npz_keeps_empty_dimensions_two_dimensional(free):
    archive = _load_npz(model_npz(free))
    assert archive["B"].shape == (1, 0) and archive["D"].shape == (2, 0)
    assert archive["inputs"].shape == (0,)
    assert archive["x0"].tolist() == [3.0]


def test_npz_of_a_sparse_model_stores_csr_components(ladder):
    assert ladder.is_sparse
    archive = _load_npz(model_npz(ladder))
    assert "A" not in archive.files
    rebuilt = {
        name: sp.csr_array(
            (archive[f"{name}_data"], archive[f"{name}_indices"], archive[f"{name}_indptr"]),
            shape=tuple(archive[f"{name}_shape"]),
        )
        for name in "ABCD"
    }
    for name in "ABCD":
        assert (rebuilt[name] != sp.csr_array(getattr(ladder, name))).nnz == 0
    assert len(archive["states"]) == 1001 and archive["states"][-1] == "v_C1001"


def test_npz_eliminated_elements_and_reasons():
    model = netc.compile(netc.load(SAMPLES / "degenerate_parallel_capacitors.cir"))
    archive = _load_npz(model_npz(model))
    assert list(archive["eliminated_element"]) == [e.element for e in model.eliminated] != []
    assert list(archive["eliminated_reason"]) == [e.reason for e in model.eliminated]


# -- mat -------------------------------------------------------------------------------


def _load_mat(data: bytes) -> dict:
    return scipy.io.loadmat(io.BytesIO(data), simplify_cells=True)["model"]


def test_mat_struct_reloads_exact_matrices_and_names_as_cells(hier):
    raw = scipy.io.loadmat(io.BytesIO(model_mat(hier)))["model"]
    assert raw["StateName"][0, 0].shape == (4, 1)  # an n x 1 cell array, as MATLAB's ss keeps it
    struct = _load_mat(model_mat(hier))
    _assert_same_matrices(hier, struct)
    assert list(struct["StateName"]) == list(hier.states)
    assert list(struct["InputName"]) == list(hier.inputs)
    assert list(struct["OutputName"]) == list(hier.outputs)
    assert np.array_equal(struct["x0"], hier.x0)
    assert struct["Title"] == hier.title


def test_mat_sparse_model_is_matlab_sparse(ladder):
    struct = _load_mat(model_mat(ladder))
    assert sp.issparse(struct["A"]) and struct["A"].shape == (1001, 1001)
    _assert_same_matrices(ladder, struct)


def test_mat_empty_input_cell(free):
    struct = scipy.io.loadmat(io.BytesIO(model_mat(free)))["model"][0, 0]
    assert struct["InputName"].shape == (0, 1) and struct["B"].shape == (1, 0) and struct["D"].shape == (2, 0)


# -- matlab ----------------------------------------------------------------------------


def _read_matlab(text: str) -> dict:
    """The assignments of a netc .m script: dense literals, zeros, sparse from ijv, column vectors, cells."""
    values: dict = {}
    for match in re.finditer(r"^(\w+) = \[\n(.*?)\n\];$", text, re.M | re.S):
        rows = [[float(v) for v in row.strip().rstrip(";").split(", ")] for row in match[2].split("\n")]
        values[match[1]] = np.array(rows)
    for match in re.finditer(r"^(\w+) = zeros\((\d+), (\d+)\);$", text, re.M):
        values[match[1]] = np.zeros((int(match[2]), int(match[3])))
    ijv_blocks = list(re.finditer(r"^ijv = \[\n(.*?)\n\];\n(\w+) = sparse\(.*?, (\d+), (\d+)\);$", text, re.M | re.S))
    for match in ijv_blocks:
        triplets = np.array([[float(v) for v in row.split(", ")] for row in match[1].split("\n")])
        shape = (int(match[3]), int(match[4]))
        values[match[2]] = sp.coo_array((triplets[:, 2], (triplets[:, 0] - 1, triplets[:, 1] - 1)), shape=shape)
    for match in re.finditer(r"^(\w+) = sparse\((\d+), (\d+)\);$", text, re.M):
        values[match[1]] = sp.coo_array((int(match[2]), int(match[3])))
    x0 = re.search(r"^x0 = (?:\[(.*)\]|zeros\(0, 1\));$", text, re.M)
    if x0:
        values["x0"] = np.array([float(v) for v in x0[1].split("; ")]) if x0[1] else np.zeros(0)
    for key in ("StateName", "InputName", "OutputName"):
        cell = re.search(rf"'{key}', (\{{.*?\}}|cell\(0, 1\))", text)
        values[key] = re.findall(r"'((?:[^']|'')*)'", cell[1]) if cell[1].startswith("{") else []
    return values


def test_matlab_script_builds_ss_with_the_exact_numbers_and_names(hier):
    text = model_matlab(hier)
    assert re.search(r"^sys = ss\(A, B, C, D, \.\.\.$", text, re.M)
    values = _read_matlab(text)
    _assert_same_matrices(hier, values)
    assert np.array_equal(values["x0"], hier.x0)
    assert values["StateName"] == list(hier.states)
    assert values["InputName"] == list(hier.inputs)
    assert values["OutputName"] == list(hier.outputs)
    assert "'Name', 'hierarchical stages'" in text
    assert "%   v_X1.C1 = v(X1.a)" in text


def test_matlab_numbers_are_the_shortest_exact_decimals():
    model = netc.compile(netc.parse("thirds\nV1 1 0 AC 1\nR1 1 2 3k\nC1 2 0 1u\n.print ac v(2)\n"))
    assert model.A[0, 0] == -1 / 3e-3
    assert f"A = [\n  {-1 / 3e-3!r}\n];" in model_matlab(model)


def test_matlab_empty_dimensions_are_zeros(free):
    text = model_matlab(free)
    assert "B = zeros(1, 0);" in text and "D = zeros(2, 0);" in text and "'InputName', cell(0, 1)" in text
    values = _read_matlab(text)
    _assert_same_matrices(free, values)


def test_matlab_sparse_model_uses_sparse_triplets_and_full_in_ss(ladder):
    text = model_matlab(ladder)
    assert "sys = ss(full(A), full(B), full(C), full(D), ..." in text
    values = _read_matlab(text)
    _assert_same_matrices(ladder, values)
    assert len(values["StateName"]) == 1001


def test_descriptor_matlab_dss_has_the_descriptor_response_with_derivative_outputs():
    circuit = netc.load(SAMPLES / "opamp_sallen_key_lowpass.cir")
    descriptor = netc.descriptor(circuit, outputs=["v(out)", "i(C2)"])
    assert descriptor.F.nnz  # i(C2) = C2 d/dt v(b)
    assert export_descriptor(descriptor, "matlab") == descriptor_matlab(descriptor)
    text = descriptor_matlab(descriptor)
    assert "sys = dss(full(A), full(B), full(C), full(D), full(E), ..." in text
    values = _read_matlab(text)
    E, A, B, C, D = (sp.csr_array(values[k]).toarray() for k in "EABCD")
    assert values["StateName"] == [*descriptor.unknowns, "d/dt v(b)"]
    assert values["OutputName"] == ["v(out)", "i(C2)"]
    exact = {k: getattr(descriptor, k).toarray() for k in "EABCFD"}
    for s in (2j * np.pi * 100.0, 2j * np.pi * 3e3, 500.0 + 1e4j):
        mna = np.linalg.solve(s * exact["E"] - exact["A"], exact["B"])
        expected = (exact["C"] + s * exact["F"]) @ mna + exact["D"]
        got = C @ np.linalg.solve(s * E - A, B) + D
        np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-15)


# -- modelica --------------------------------------------------------------------------


def _read_modelica_matrix(text: str, name: str) -> np.ndarray:
    match = re.search(rf"^    {name} = (\[.*\]|zeros\((\d+), (\d+)\)),$", text, re.M)
    if match[2] is not None:
        return np.zeros((int(match[2]), int(match[3])))
    return np.array([[float(v) for v in row.split(", ")] for row in match[1][1:-1].split("; ")])


def test_modelica_model_carries_the_exact_matrices_and_valid_connector_names(hier):
    text = model_modelica(hier)
    assert "Modelica.Blocks.Continuous.StateSpace plant(" in text
    _assert_same_matrices(hier, {k: _read_modelica_matrix(text, k) for k in "ABCD"})
    x_start = re.search(r"x_start = \{(.*)\}\);", text)[1]
    assert [float(v) for v in x_start.split(", ")] == hier.x0.tolist()
    connectors = re.findall(r"Modelica\.Blocks\.Interfaces\.Real(Input|Output) (\S+) \"(.*)\";", text)
    assert [(kind, ident) for kind, ident, _ in connectors] == [
        ("Input", "V1"),
        ("Input", "X1_Vs"),
        ("Input", "X2_Vs"),
        ("Input", "I1"),
        ("Output", "v_3"),
        ("Output", "i_L1"),
        ("Output", "i_X1_E1"),
        ("Output", "v_X1_mid_3"),
        ("Output", "i_X2_R1"),
    ]
    assert [signal for _, _, signal in connectors] == [*hier.inputs, *hier.outputs]
    for _, ident, _ in connectors:
        assert re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", ident)
    assert "connect(plant.y[5], i_X2_R1);" in text and "connect(I1, plant.u[4]);" in text
    assert re.search(r"^model hierarchical_stages \"hierarchical stages\"$", text, re.M)
    assert text.rstrip().endswith("end hierarchical_stages;")
    assert "//   x[1]: v_X1.C1 = v(X1.a)" in text


def test_modelica_without_inputs_writes_empty_matrices(free):
    text = model_modelica(free, name="Decay")
    assert "B = zeros(1, 0)," in text and "D = zeros(2, 0)," in text
    assert text.startswith('model Decay "free rc decay"')
    assert "RealInput" not in text


# -- latex -----------------------------------------------------------------------------


def _read_latex_number(text: str) -> float:
    r"""``-2.5``, ``2.5 \times 10^{-7}``, ``-10^{3}`` -> float."""
    found = re.fullmatch(r"(-?[0-9.]+)? ?(?:\\times )?(-)?(?:10\^\{(-?\d+)\})?", text.strip())
    assert found and (found[1] or found[3]), text
    mantissa = float(found[1]) if found[1] else (-1.0 if found[2] else 1.0)
    return mantissa * 10.0 ** int(found[3]) if found[3] else mantissa


def _read_bmatrix(body: str) -> np.ndarray:
    return np.array([[_read_latex_number(v) for v in row.split(" & ")] for row in body.split(r" \\ ")])


def _rounded(value: float) -> float:
    """What a report shows: ten significant digits (netc.compiler.report.terms)."""
    return float(f"{value:.10g}")


def test_latex_model_has_the_equations_the_typeset_names_and_the_rounded_matrices(hier):
    text = model_latex(hier)
    assert text.startswith("$$\n\\begin{aligned}") and text.rstrip().endswith("\\end{aligned}\n$$")
    assert r"\dot{\mathbf{x}} &= A\,\mathbf{x} + B\,\mathbf{u}" in text
    assert r"\mathbf{y} &= C\,\mathbf{x} + D\,\mathbf{u}" in text
    assert r"\begin{bmatrix} v_{X1.C1} \\ v_{X2.C1} \\ i_{L1} \\ i_{L2} \end{bmatrix}" in text
    assert r"v(\mathrm{X1.mid},\mathrm{3})" in text and r"\mathrm{V1}" in text
    pattern = r"\b([ABCD]) &?= \\begin\{bmatrix\} (.*?) \\end\{bmatrix\}"
    matrices = {m[1]: _read_bmatrix(m[2]) for m in re.finditer(pattern, text)}
    for name, expected in zip("ABCD", hier.dense()):
        np.testing.assert_array_equal(matrices[name], np.vectorize(_rounded)(expected), err_msg=name)
    assert hier._repr_latex_() == text


def test_latex_writes_powers_of_ten_in_math():
    # R = 1 ohm, C = 1 pF: A = -1/(RC) = -1e12, B = 1e12 (written 10^{12}, not 1e+12)
    text = model_latex(netc.compile(netc.parse("rc\nV1 1 0 AC 1\nR1 1 2 1\nC1 2 0 1p\n.print ac v(2)\n")))
    assert r"A &= \begin{bmatrix} -10^{12} \end{bmatrix},\quad B = \begin{bmatrix} 10^{12} \end{bmatrix}" in text


def test_latex_of_a_large_model_shows_its_corners_and_its_size():
    # a 300-section RC ladder: A is tridiagonal, -2/(RC) on the diagonal but -1/(RC) at the far end
    n = 300
    lines = ["ladder", "V1 n0 0 AC 1"] + [f"R{k} n{k - 1} n{k} 1k\nC{k} n{k} 0 1u" for k in range(1, n + 1)]
    model = netc.compile(netc.parse("\n".join(lines + [f".print ac v(n{n})"])))
    text = model_latex(model)
    assert len(text) < 3000  # every entry would be about 560 kB
    top = r"-2000 & 1000 & 0 & \cdots & 0"
    bottom = r"0 & 0 & 0 & \cdots & -1000"
    assert rf"A &= \begin{{bmatrix}} {top} \\ " in text
    assert rf"\vdots & \vdots & \vdots & \ddots & \vdots \\ {bottom} \end{{bmatrix}}_{{300 \times 300}}" in text
    assert r"\mathbf{x} &= \begin{bmatrix} v_{C1} \\ v_{C2} \\ v_{C3} \\ \vdots \\ v_{C300} \end{bmatrix}" in text
    assert model._repr_latex_() == text


def test_latex_names_are_typeset_and_escaped():
    assert name_latex("v_C1") == "v_{C1}"
    assert name_latex("i_L1") == "i_{L1}"
    assert name_latex("v_C_load") == r"v_{C\_load}"
    assert name_latex("v(out)") == r"v(\mathrm{out})"
    assert name_latex("i(X1.R1)") == r"i(\mathrm{X1.R1})"
    assert name_latex("V1") == r"\mathrm{V1}"


def test_latex_wide_matrices_use_an_array_past_ten_columns():
    lines = ["twelve rc", "V1 n0 0 AC 1"] + [f"R{k} n{k - 1} n{k} 1k\nC{k} n{k} 0 1u" for k in range(1, 13)]
    model = netc.compile(netc.parse("\n".join(lines + [".print ac v(n12)"])))
    text = model_latex(model)
    assert r"A &= \left[\begin{array}{rrrrrrrrrrrr}" in text
    assert r"B = \begin{bmatrix}" in text


def test_latex_without_inputs_leaves_out_the_input_terms(free):
    text = model_latex(free)
    assert r"\dot{\mathbf{x}} &= A\,\mathbf{x} \\" in text and r"\mathbf{u}" not in text and "B =" not in text


def _read_polynomial(text: str) -> dict[int, float]:
    """``c\\,s^{k} + ... - c`` -> {power: coefficient}."""
    first, *rest = re.split(r" ([+-]) ", text)
    signed = [("-", first[1:]) if first.startswith("-") else ("+", first), *zip(rest[::2], rest[1::2])]
    terms = {}
    for sign, body in signed:
        coefficient, _, variable = body.rpartition(r"\,") if r"\," in body else (body, "", "")
        if coefficient.startswith("s"):
            coefficient, variable = "1", coefficient
        power = int(re.fullmatch(r"s(?:\^\{(\d+)\})?", variable)[1] or 1) if variable else 0
        terms[power] = float(coefficient) * (-1.0 if sign == "-" else 1.0)
    return terms


def test_latex_transfer_function_fraction_carries_the_rounded_coefficients():
    circuit = netc.load(SAMPLES / "s1_ex1_11_rrlc.cir")
    (function,) = netc.transfer_functions(circuit)
    text = transfer_latex(function)
    assert function._repr_latex_() == text
    fractions = re.findall(r"\\frac\{(.*?)\}\{(.*?)\}(?= =|\n)", text)
    assert fractions[0] == (r"i(\mathrm{R2})", r"\mathrm{V1}")
    numerator, denominator = fractions[1]
    num, den = _read_polynomial(numerator), _read_polynomial(denominator)
    degree = len(function.num) - 1
    assert num == {degree - k: _rounded(c) for k, c in enumerate(function.num) if c != 0}
    degree = len(function.den) - 1
    assert den == {degree - k: _rounded(c) for k, c in enumerate(function.den) if c != 0}
    # the factored form: gain, the zero at 0 as s, real poles as (s + a)
    assert f"{_rounded(function.gain):.10g}" in fractions[2][0] and r"\,s" in fractions[2][0]
    for pole in function.poles:
        assert f"(s + {-pole.real:.10g})" in fractions[2][1]


def test_latex_transfer_function_has_no_float_noise():
    # R = 10, L = 10 mH, C = 100 uF: H = 1/(LC) / (s^2 + R/L s + 1/(LC)) = 1e6 / (s^2 + 1000 s + 1e6),
    # which the model computes as 999999.9999999978 / (s^2 + 1000.0000000000001 s + 1e6)
    (function,) = netc.transfer_functions(netc.load(SAMPLES / "course_second_order_step_rlc.cir"))
    assert function.num[0] != 1e6 and function.den[1] != 1e3  # the noise the report must not show
    text = transfer_latex(function)
    assert r"\frac{1000000}{s^{2} + 1000\,s + 1000000}" in text


def test_latex_transfer_function_with_complex_poles_factors_as_a_quadratic():
    (function,) = netc.transfer_functions(netc.load(SAMPLES / "opamp_sallen_key_lowpass.cir"))
    text = transfer_latex(function)
    assert re.search(r"\\frac\{[0-9.e+]+\}\{s\^\{2\} \+ [0-9.e+]+\\,s \+ [0-9.e+]+\}", text)
    assert text.count(r"\frac") == 2  # the factored form reads the same: written once


# -- spice -----------------------------------------------------------------------------


def _spice_circuit(text: str):
    return netc.parse(circuit_spice(netc.parse(text)))


def test_spice_export_writes_flattened_names_and_exact_values():
    text = circuit_spice(netc.parse(HIER))
    assert text.splitlines()[0] == "hierarchical stages"
    assert "R.X1.R1 1 X1.mid 1000.0" in text
    assert "F.X2.F1 X2.a 0 V.X2.Vs 0.5" in text
    assert "L1 3 4 0.001 IC=0.1" in text and "K1 L1 L2 0.5" in text
    assert "I1 0 3 DC 0.001 AC 0.001 30.0 PULSE(0.0 0.001 1e-06 1e-06 1e-06 1e-05)" in text
    assert "V1 1 0 DC 1.0 AC 1.0 0.0 SIN(0.0 1.0 1000.0)" in text
    assert ".ic v(X1.a)=0.5" in text and ".ac dec 10 1.0 100000.0" in text and ".tran 1e-06 0.001" in text
    assert ".probe v(3) i(L1) i(F.X1.E1.out) v(X1.mid,3) i(R.X2.R1)" in text
    assert text.rstrip().endswith(".end")


def test_spice_export_reads_back_to_the_same_elements():
    original = netc.parse(HIER)
    reread = _spice_circuit(HIER)
    letters = {"resistor": "R", "capacitor": "C", "inductor": "L", "mutual": "K", "vsource": "V",
               "isource": "I", "cccs": "F"}  # fmt: skip
    by_name = {e.name: e for e in reread.elements}
    for element in original.elements:
        if element.kind == "opamp":
            assert {f"V.{element.name}.in", f"F.{element.name}.in", f"F.{element.name}.out"} <= set(by_name)
            continue
        changes = {"name": spice_element_name(element.name, letters[element.kind])}
        if element.kind == "cccs":
            changes["control"] = spice_element_name(element.control, "V")
        assert by_name[changes["name"]] == dataclasses.replace(element, **changes)
    assert reread.analyses == original.analyses
    assert reread.initial_conditions == original.initial_conditions
    assert reread.nodes == original.nodes
    assert [str(s) for s in reread.outputs] == ["v(3)", "i(L1)", "i(F.X1.E1.out)", "v(X1.mid,3)", "i(R.X2.R1)"]


def test_spice_export_keeps_options_pwl_and_uic():
    text = """pwl
V1 1 0 PWL(0 0 1m 1 2m 0 r=0 td=1m)
R1 1 2 1k
C1 2 0 1u IC=0.25
.options reltol=1e-4 klu
.tran 10u 5m 0 1u uic
.dc V1 0 1 0.1
.op
"""
    original, reread = netc.parse(text), _spice_circuit(text)
    assert reread.elements == original.elements
    assert reread.analyses == original.analyses
    assert reread.options == original.options


def _model_response(model, s: complex) -> np.ndarray:
    return _response(*model.dense(), s)


@pytest.mark.parametrize("path", sorted(SAMPLES.glob("*.cir")), ids=lambda p: p.stem)
def test_spice_export_of_every_sample_compiles_to_the_same_response(path):
    original = netc.compile(netc.load(path))
    exported = netc.compile(netc.parse(circuit_spice(netc.load(path))))
    assert exported.states == original.states
    assert len(exported.outputs) == len(original.outputs)
    if not original.inputs:
        np.testing.assert_array_equal(exported.A, original.A)
        return
    columns = [exported.inputs.index(name) for name in original.inputs]  # ideal op-amps add V.E*.in inputs
    for s in (2j * np.pi * 10.0, 2j * np.pi * 1e4, 1e3 + 1e5j):
        expected = _model_response(original, s)
        got = _model_response(exported, s)[:, columns]
        np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-12 * np.abs(expected).max())


def test_spice_export_of_a_laplace_source_compiles_to_the_same_response():
    # regression: the realization's capacitor E1.x1, written C.E1.x1, read back as the state v_C.E1.x1
    test_spice_export_of_every_sample_compiles_to_the_same_response(SAMPLES / "delays" / "laplace_lowpass.cir")


#: a single-pole op-amp (its pole capacitor E1.Cp) inside a subcircuit instance (X1.C1)
MACRO_IN_INSTANCE = """macromodel states inside an instance
.subckt lag in out
R1 in out 1k
C1 out 0 1u
.ends
V1 1 0 AC 1
X1 1 2 lag
E1 3 0 opamp 2 3 1e5 GBW=1meg
RL 3 0 10k
.end
"""


def test_spice_export_keeps_the_states_of_instances_and_macromodels():
    original = netc.compile(netc.parse(MACRO_IN_INSTANCE))
    exported = netc.compile(_spice_circuit(MACRO_IN_INSTANCE))
    assert original.states == exported.states == ("v_X1.C1", "v_E1.Cp")
    assert exported.definitions[0] == "v_X1.C1 = v(2)"
    np.testing.assert_array_equal(exported.energy_scales, original.energy_scales)
    s = 2j * np.pi * 1e3
    np.testing.assert_allclose(_model_response(exported, s), _model_response(original, s), rtol=1e-12)


def test_a_card_spelled_like_a_flattened_element_beside_that_element_keeps_its_own_state_name():
    text = (
        "t\nV1 1 0 AC 1\nX1 1 2 lag\nR2 2 3 1k\nC.X1.C1 3 0 1n\nR3 3 4 1k\nC.X2.C1 4 0 1n\n"
        ".subckt lag a b\nR1 a b 1k\nC1 b 0 1u\n.ends\n"
    )
    assert netc.compile(netc.parse(text)).states == ("v_X1.C1", "v_C.X1.C1", "v_X2.C1")


@needs_ngspice
@pytest.mark.ngspice
def test_spice_export_of_a_laplace_source_runs_in_ngspice_with_the_original_ac_response():
    # ngspice 39 reads no LAPLACE card, so the export (its realization) is held against netc's ac of the
    # original and against the closed form H(s) = w0^2 / (s^2 + s w0 / Q + w0^2), f0 = 1 kHz, Q = 2
    circuit = netc.load(SAMPLES / "delays" / "laplace_lowpass.cir")
    freqs = np.array([1.0, 37.0, 1e3, 2.2e4, 1e5])
    _, exported = ngspice.run_ac(circuit_spice(circuit), ["v(out)"], freqs)
    _, ours = netc.ac(circuit, freqs, outputs=["v(out)"])
    s, w0, q = 2j * np.pi * freqs, 2 * np.pi * 1e3, 2.0
    closed_form = w0**2 / (s**2 + s * w0 / q + w0**2)
    np.testing.assert_allclose(ours["v(out)"], closed_form, rtol=1e-12)
    np.testing.assert_allclose(exported["v(out)"], ours["v(out)"], rtol=1e-6, atol=1e-9)


def _ac_phasors(model) -> np.ndarray:
    return np.array([src.ac_magnitude * np.exp(1j * np.deg2rad(src.ac_phase)) for src in model.sources])


def _ngspice_signal(name: str, circuit) -> str:
    """netc's signal name in the exported netlist (an element's current under its SPICE name)."""
    match = re.fullmatch(r"i\((.*)\)", name)
    if not match:
        return name
    element = circuit.element(match[1])
    if element.kind == "opamp" and element.gain is None:
        return f"i(F.{element.name}.out)"
    letter = {"resistor": "R", "inductor": "L", "vsource": "V", "capacitor": "C"}[element.kind]
    return f"i({spice_element_name(element.name, letter)})"


#: circuits without a DC operating point, which ngspice solves for before any AC analysis (the harness
#: rejects its singular-matrix fallback): a current source into a series RLC (a capacitor cutset), and
#: the ideal integrator, whose output is free at DC once its op-amp is the exact nullor (the original
#: passes only because the reference writes the op-amp as a gain of 1e9)
NO_DC_POINT = {"degenerate_current_driven_series_rlc", "opamp_integrator"}
AC_SAMPLES = [
    p
    for p in sorted(SAMPLES.glob("*.cir"))
    if re.search(r"^[VI]\S* .*\bAC\b", p.read_text(), re.M | re.I) and p.stem not in NO_DC_POINT
]


@needs_ngspice
@pytest.mark.ngspice
@pytest.mark.parametrize("path", [*AC_SAMPLES, "HIER"], ids=lambda p: getattr(p, "stem", p))
def test_spice_export_runs_in_ngspice_with_the_original_ac_response(path):
    text = HIER if path == "HIER" else path.read_text()
    circuit = netc.parse(text)
    model = netc.compile(circuit)
    freqs = np.array([1.0, 37.0, 1e3, 2.2e4, 1e5])
    signals = [_ngspice_signal(name, circuit) for name in model.outputs]
    _, exported = ngspice.run_ac(circuit_spice(circuit), signals, freqs)
    u = _ac_phasors(model)
    for row, (name, signal) in enumerate(zip(model.outputs, signals)):
        expected = np.array([(_model_response(model, 2j * np.pi * f) @ u)[row] for f in freqs])
        scale = np.abs(expected).max()
        np.testing.assert_allclose(exported[signal], expected, rtol=1e-6, atol=1e-9 * scale, err_msg=name)
    if path != "HIER":  # the original netlist, its ideal op-amps as gain-1e9 VCVSs
        plain = [s for s in model.outputs if not (s.startswith("i(") and circuit.element(s[2:-1]).kind == "opamp")]
        _, reference = ngspice.run_ac(ngspice.to_ngspice(text), plain, freqs)
        for name in plain:
            scale = np.abs(reference[name]).max()
            got = exported[_ngspice_signal(name, circuit)]
            np.testing.assert_allclose(got, reference[name], rtol=1e-6, atol=1e-9 * scale, err_msg=name)


# -- csv of responses ------------------------------------------------------------------


def test_csv_writes_complex_responses_as_re_im_columns_exactly():
    freqs = np.array([1.0, 1e3])
    values = np.array([1 / 3 + 2j / 3, -0.1 - 1e-17j])
    rows = list(csv.reader(io.StringIO(responses_csv(freqs, {"v(a,b)": values, "i(R1)": [0.5, 0.25]}, "freq"))))
    assert rows[0] == ["freq", "v(a,b) re", "v(a,b) im", "i(R1)"]
    got = np.array(rows[1:], dtype=float)
    assert np.array_equal(got[:, 0], freqs)
    assert np.array_equal(got[:, 1] + 1j * got[:, 2], values)
    assert got[:, 3].tolist() == [0.5, 0.25]


def test_csv_db_deg_columns():
    text = responses_csv([10.0], {"v(out)": np.array([-1j])}, "freq", complex_as="db_deg")
    rows = list(csv.reader(io.StringIO(text)))
    assert rows == [["freq", "v(out) mag_db", "v(out) phase_deg"], ["10.0", "0.0", "-90.0"]]


def test_csv_time_columns_and_errors():
    text = responses_csv(np.array([0.0, 1e-3]), {"v(1)": np.array([3.0, 1.1])}, "time")
    assert text == "time,v(1)\n0.0,3.0\n0.001,1.1\n"
    with pytest.raises(ValueError, match="2 points"):
        responses_csv([0.0], {"v(1)": [1.0, 2.0]}, "time")
    with pytest.raises(ValueError, match="complex_as"):
        responses_csv([0.0], {}, "time", complex_as="polar")


# -- python interop --------------------------------------------------------------------


def test_to_control_has_the_matrices_response_and_mapped_names(hier):
    control = pytest.importorskip("control")
    system = hier.to_control()
    assert isinstance(system, control.StateSpace)
    assert system.state_labels == ["v_X1:C1", "v_X2:C1", "i_L1", "i_L2"]
    assert system.input_labels == ["V1", "X1:Vs", "X2:Vs", "I1"]
    assert system.output_labels == ["v(3)", "i(L1)", "i(X1:E1)", "v(X1:mid,3)", "i(X2:R1)"]
    assert [from_control_name(n) for n in system.output_labels] == list(hier.outputs)
    for s in (2j * np.pi * 50.0, 2j * np.pi * 5e3, 100.0 + 3e4j):
        np.testing.assert_allclose(system(s), _model_response(hier, s), rtol=1e-12)


@pytest.mark.filterwarnings("ignore::scipy.signal.BadCoefficients")  # scipy's freqresp goes through ss2tf
@pytest.mark.parametrize("name", ["opamp_sallen_key_lowpass", "s1_ex1_11_rrlc", "s0_ex6_3c_rc_cr_ladder"])
def test_to_scipy_and_transfer_functions_have_the_matrices_response(name):
    import scipy.signal

    circuit = netc.load(SAMPLES / f"{name}.cir")
    model = netc.compile(circuit)
    w = np.array([3.0, 300.0, 3e4, 3e6])
    expected = np.array([_model_response(model, 1j * wk) for wk in w])  # (freq, p, m)
    system = model.to_scipy()
    assert isinstance(system, scipy.signal.StateSpace)
    for row in range(len(model.outputs)):
        for col in range(len(model.inputs)):
            siso = scipy.signal.StateSpace(system.A, system.B[:, [col]], system.C[[row]], system.D[[row]][:, [col]])
            _, h = scipy.signal.freqresp(siso, w)
            np.testing.assert_allclose(h, expected[:, row, col], rtol=1e-9)
    for function in netc.transfer_functions(circuit):
        row, col = model.outputs.index(function.output), model.inputs.index(function.input)
        np.testing.assert_allclose(function(1j * w), expected[:, row, col], rtol=1e-9)
        _, h = scipy.signal.freqresp(function.to_scipy(), w)
        np.testing.assert_allclose(h, expected[:, row, col], rtol=1e-9)
        if pytest.importorskip("control"):
            tf = function.to_control()
            assert tf.input_labels == [control_name(function.input)]
            np.testing.assert_allclose([complex(tf(1j * wk)) for wk in w], expected[:, row, col], rtol=1e-9)
