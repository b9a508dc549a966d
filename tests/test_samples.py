"""The course exercises in ``samples/`` against netc's Python API.

Every ``samples/*.cir`` (and ``samples/nonlinear/*.cir``) starts with a header
comment and carries its answer as machine-readable lines, one per line, JSON
after the colon::

    * expect states: ["v_C1", "i_L1"]          model.states
    * expect inputs: ["V1"]                    model.inputs
    * expect outputs: ["v(2)"]                 model.outputs (the .print/.probe signals)
    * expect A: [[-1.0, -1.0], [1.0, -2.0]]    model.A (also B, C, D)
    * expect x0: [0.0, 0.0]                    model.x0 (from IC=)
    * expect eliminated: ["C2"]                [e.element for e in model.eliminated]
    * expect poles: [[-1.0, 0.0], [-2.0, 0.0]] eigenvalues of model.A (natural frequencies)
    * expect tf V1 v(2): {"num": [...], "den": [...], "poles": [[re, im]...], "zeros": [...]}
                                               netc.transfer_functions(ckt, inputs=[V1], outputs=[v(2)])[0]
    * expect impedance 1 0: {"num": [...], "den": [...]}        netc.impedance(ckt, "1", "0")
    * expect op: {"v(2)": 0.5, "i(V1)": -0.5}  netc.operating_point(ckt) (device vectors such as
                                               "@q1[ic]" and internal nodes "v(Q1#b)" too)
    * expect rejected: ["i(C1)"]              netc.compile(ckt, outputs=[sig]) raises netc.NetcError
                                               (the output needs an input's derivative)
    * expect c2d zoh 1.0: {"F": [[...]], "G": [[...]]}
                                               the compiled (A, B) discretized (scipy.signal.cont2discrete)
    * expect c2d-tf V1 v(2) tustin 1.0: {"num": [...], "den": [...]}
                                               the transfer function discretized; methods zoh,
                                               tustin, forward_euler, backward_euler, matched

Polynomials are in descending powers with a monic denominator.  The c2d lines
record the lecture notes' discretization answers (corrected); they are checked
by discretizing netc's continuous model with scipy, so they test that model and
keep the notes' numbers machine-readable for the solvers' own tests
(``parse_sample`` is importable).

Comparisons use ``numpy.testing.assert_allclose(rtol=1e-9, atol=1e-12)`` with
one refinement so that exact zeros are judged at the problem's own scale: the
atol of a matrix is 1e-12 times its largest expected entry, and polynomials are
compared after the frequency scaling s -> rho s (rho = the largest root) and
normalization by their largest coefficient.  Poles and zeros are compared as
multisets (nearest match), with the looser tolerance eps^(1/m) that an m-fold
root allows, plus the exact check that their monic polynomials agree.
"""

from __future__ import annotations

import functools
import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest

SAMPLES_DIR = Path(__file__).resolve().parent.parent / "samples"
RTOL, ATOL = 1e-9, 1e-12


# ============================================================================ the expect-line parser


class ExpectationError(ValueError):
    """A malformed ``* expect`` line; the message says where and why."""


@dataclass(frozen=True)
class Expectation:
    path: Path
    line: int
    kind: str
    args: tuple
    value: object = field(compare=False)
    text: str = field(compare=False, default="")

    @property
    def id(self) -> str:
        return self.kind + "".join(f"-{a}" for a in self.args)


# kind -> (argument names, validator of the JSON value)
def _strings(value):
    if not isinstance(value, list) or not all(isinstance(x, str) for x in value):
        raise ValueError("expected a JSON list of strings")
    return value


def _number(x, what="value"):
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
        raise ValueError(f"{what} {x!r} is not a finite number")
    return float(x)


def _vector(value, what="vector"):
    if not isinstance(value, list):
        raise ValueError(f"expected a JSON list of numbers for the {what}")
    return [_number(x, f"{what} entry") for x in value]


def _matrix(value, what="matrix"):
    if not isinstance(value, list):
        raise ValueError(f"expected a JSON list of rows for the {what}")
    rows = []
    for r in value:
        if not isinstance(r, list):
            raise ValueError(f"every row of the {what} must be a list (got {r!r})")
        rows.append([_number(x, f"{what} entry") for x in r])
    if len({len(r) for r in rows}) > 1:
        raise ValueError(f"the rows of the {what} have different lengths {[len(r) for r in rows]}")
    return rows


def _pairs(value, what="roots"):
    if not isinstance(value, list):
        raise ValueError(f"expected a JSON list of [re, im] pairs for the {what}")
    out = []
    for p in value:
        if not isinstance(p, list) or len(p) != 2:
            raise ValueError(f"each of the {what} must be an [re, im] pair (got {p!r})")
        out.append(complex(_number(p[0], "real part"), _number(p[1], "imaginary part")))
    return out


def _object(value, required, optional=()):
    if not isinstance(value, dict):
        raise ValueError(f"expected a JSON object with keys {list(required)}")
    missing = [k for k in required if k not in value]
    unknown = [k for k in value if k not in required and k not in optional]
    if missing:
        raise ValueError(f"missing key(s) {missing}")
    if unknown:
        raise ValueError(f"unknown key(s) {unknown}; allowed: {list(required) + list(optional)}")
    return value


def _rational(value):
    obj = _object(value, ("num", "den"), ("poles", "zeros"))
    out = {"num": _vector(obj["num"], "num"), "den": _vector(obj["den"], "den")}
    if not out["den"] or out["den"][0] == 0:
        raise ValueError("den must be non-empty with a non-zero leading coefficient")
    if abs(out["den"][0] - 1.0) > 1e-12:
        raise ValueError(f"den must be monic (leading coefficient 1, got {out['den'][0]!r})")
    for k in ("poles", "zeros"):
        if k in obj:
            out[k] = _pairs(obj[k], k)
    return out


def _op(value):
    if not isinstance(value, dict) or not value:
        raise ValueError("expected a non-empty JSON object {signal: value}")
    return {str(k): _number(v, f"value of {k}") for k, v in value.items()}


def _ss_discrete(value):
    obj = _object(value, ("F", "G"), ("H", "J"))
    return {k: _matrix(v, k) for k, v in obj.items()}


def _ts(text):
    ts = float(text)
    if not (ts > 0 and math.isfinite(ts)):
        raise ValueError(f"the sampling period {text!r} must be a positive number")
    return ts


_C2D_METHODS = ("zoh", "tustin", "forward_euler", "backward_euler", "matched")


def _method(text):
    if text not in _C2D_METHODS:
        raise ValueError(f"unknown discretization method {text!r}; use one of {list(_C2D_METHODS)}")
    return text


KINDS = {
    "states": ((), _strings),
    "inputs": ((), _strings),
    "outputs": ((), _strings),
    "A": ((), _matrix),
    "B": ((), _matrix),
    "C": ((), _matrix),
    "D": ((), _matrix),
    "x0": ((), _vector),
    "eliminated": ((), _strings),
    "poles": ((), _pairs),
    "tf": (("SOURCE", "SIGNAL"), _rational),
    "impedance": (("NODE1", "NODE2"), lambda v: _object(v, ("num", "den")) and _rational(v)),
    "op": ((), _op),
    "rejected": ((), _strings),
    "c2d": (("METHOD", "TS"), _ss_discrete),
    "c2d-tf": (("SOURCE", "SIGNAL", "METHOD", "TS"), _rational),
}
_ARG_CHECKS = {"METHOD": _method, "TS": _ts}

_EXPECT = re.compile(r"^\*\s*expect\b(?P<rest>.*)$", re.IGNORECASE)
_HEAD = re.compile(r"^\s+(?P<kind>[A-Za-z][A-Za-z0-9_-]*)(?P<args>[^:]*):(?P<json>.*)$")


def parse_expect_line(text: str, path: Path | str = "<string>", line: int = 0) -> Expectation | None:
    """The expectation on one netlist line, None when the line is not an ``* expect`` line.

    Raises ExpectationError ("FILE:LINE: why" plus the line) when it is one but malformed.
    """
    m = _EXPECT.match(text)
    if not m:
        return None

    def fail(why):
        raise ExpectationError(f"{path}:{line}: malformed expect line: {why}\n    {text.strip()}")

    head = _HEAD.match(m.group("rest"))
    if not head:
        fail("expected '* expect KIND [ARGS]: JSON'")
    kind = head.group("kind")
    if kind not in KINDS:
        fail(f"unknown kind {kind!r}; known kinds: {', '.join(KINDS)}")
    names, validate = KINDS[kind]
    args = tuple(head.group("args").split())
    if len(args) != len(names):
        usage = " ".join([kind, *names])
        fail(f"'{kind}' takes {len(names)} argument(s) ({usage}), got {len(args)}: {list(args)}")
    try:
        checked = tuple(_ARG_CHECKS.get(n, str)(a) for n, a in zip(names, args))
    except ValueError as exc:
        fail(str(exc))
    raw = head.group("json").strip()
    if not raw:
        fail("nothing after the colon")
    try:
        data = json.loads(raw)
    except json.JSONDecodeError as exc:
        fail(f"invalid JSON ({exc.msg} at column {exc.colno} of the value)")
    try:
        value = validate(data)
    except ValueError as exc:
        fail(f"bad value for '{kind}': {exc}")
    return Expectation(Path(path), line, kind, checked, value, text.rstrip("\n"))


def parse_expectations(text: str, path: Path | str = "<string>") -> list[Expectation]:
    """Every expectation of a netlist text, in order; raises on the first malformed line or repeat."""
    found, seen = [], {}
    for number, line in enumerate(text.splitlines(), start=1):
        exp = parse_expect_line(line, path, number)
        if exp is None:
            continue
        key = (exp.kind, exp.args)
        if key in seen:
            raise ExpectationError(
                f"{path}:{number}: repeated expectation '{exp.id}' (first on line {seen[key]})\n    {line.strip()}"
            )
        seen[key] = number
        found.append(exp)
    return found


@dataclass
class Sample:
    path: Path
    text: str
    expectations: list
    error: ExpectationError | None = None

    @property
    def name(self) -> str:
        return self.path.stem

    def get(self, kind, default=None):
        for e in self.expectations:
            if e.kind == kind and not e.args:
                return e.value
        return default


def parse_sample(path: Path) -> Sample:
    text = path.read_text()
    try:
        return Sample(path, text, parse_expectations(text, path))
    except ExpectationError as exc:
        return Sample(path, text, [], exc)


def sample_paths():
    """The course samples, then the non-linear ones (``samples/nonlinear/``: only their ``op`` lines, until
    the linear models take non-linear circuits)."""
    return sorted(SAMPLES_DIR.glob("*.cir")) + sorted((SAMPLES_DIR / "nonlinear").glob("*.cir"))


SAMPLES = [parse_sample(p) for p in sample_paths()]


# ============================================================================ comparison helpers


def _dense(x):
    if hasattr(x, "toarray"):
        x = x.toarray()
    return np.asarray(x, dtype=float)


def assert_matrix(actual, expected, shape, what):
    actual = _dense(actual)
    exp = np.asarray(expected, dtype=float)
    if exp.size == 0:
        exp = np.zeros(shape)
    assert actual.shape == exp.shape, f"{what}: shape {actual.shape}, expected {exp.shape}"
    scale = max(1.0, float(np.max(np.abs(exp)))) if exp.size else 1.0
    np.testing.assert_allclose(actual, exp, rtol=RTOL, atol=ATOL * scale, err_msg=what)


def _multiplicity(roots, tol=1e-9):
    return [sum(abs(r - q) <= tol * max(1.0, abs(r)) for q in roots) for r in roots]


def assert_roots(actual, expected, what, scale=None):
    """Multisets of complex roots, nearest-match; then their monic polynomials, scaled.

    ``scale`` is the problem's frequency scale (default: the largest expected root, at least 1):
    a simple root r must be within ATOL * scale + RTOL * |r|, an m-fold one within
    (1e-14)^(1/m) * max(|r|, scale), which is what floating point allows a multiple root.
    """
    actual = np.atleast_1d(np.asarray(actual, dtype=complex))
    expected = np.asarray(expected, dtype=complex)
    assert actual.size == expected.size, (
        f"{what}: {actual.size} roots {np.sort_complex(actual)}, expected {expected.size}: {expected}"
    )
    if expected.size == 0:
        return
    scale = max(1.0, float(np.max(np.abs(expected))), scale or 0.0)
    left = list(actual)
    for r, m in sorted(zip(expected, _multiplicity(expected)), key=lambda t: -t[1]):
        k = int(np.argmin([abs(r - a) for a in left]))
        tol = ATOL * scale + RTOL * abs(r) if m == 1 else (1e-14) ** (1.0 / m) * max(abs(r), scale)
        assert abs(left[k] - r) <= tol, (
            f"{what}: no root near {r} (nearest {left[k]}, |diff| {abs(left[k] - r):.3g} > {tol:.3g}); "
            f"got {np.sort_complex(actual)}"
        )
        left.pop(k)
    rho = scale
    pa = np.real_if_close(np.poly(actual / rho), tol=1e6)
    pe = np.real_if_close(np.poly(expected / rho), tol=1e6)
    np.testing.assert_allclose(pa, pe, rtol=RTOL, atol=ATOL, err_msg=f"{what}: polynomial of the roots")


def _strip(coeffs):
    c = np.atleast_1d(np.asarray(coeffs, dtype=float))
    if c.size and np.any(c):
        big = np.max(np.abs(c))
        while c.size > 1 and abs(c[0]) <= 1e-12 * big:
            c = c[1:]
    return c


def _rho(*coefficient_lists):
    rs = [np.abs(np.roots(c)) for c in coefficient_lists if len(c) > 1]
    rs = [r for r in rs if r.size]
    return max([1.0] + [float(np.max(r)) for r in rs])


def assert_poly(actual, expected, rho, what):
    a, e = _strip(actual), np.asarray(expected, dtype=float)
    assert a.size == e.size, f"{what}: degree {a.size - 1} ({a}), expected {e.size - 1} ({e})"
    powers = rho ** np.arange(e.size - 1, -1, -1, dtype=float)
    scale = max(float(np.max(np.abs(e * powers))), 1e-300)
    np.testing.assert_allclose(a * powers / scale, e * powers / scale, rtol=RTOL, atol=ATOL, err_msg=what)


def assert_rational(actual_num, actual_den, expected, what):
    rho = _rho(expected["num"], expected["den"])
    assert_poly(actual_den, expected["den"], rho, f"{what}: den")
    assert_poly(actual_num, expected["num"], rho, f"{what}: num")


def lookup(mapping, key):
    if key in mapping:
        return mapping[key]
    folded = {str(k).lower(): v for k, v in mapping.items()}
    if key.lower() in folded:
        return folded[key.lower()]
    raise AssertionError(f"{key!r} is not among the {len(mapping)} signals returned: {sorted(map(str, mapping))}")


def discretize_tf(num, den, ts, method):
    """G(z) of a continuous G(s) = num/den; (num, den) in descending powers of z, den monic."""
    num, den = _strip(num), _strip(den)
    if method == "matched":
        if num.size != den.size:
            raise ValueError("the matched method is used here for biproper functions only")
        zeros, poles = np.roots(num), np.roots(den)
        nz, dz = np.real(np.poly(np.exp(zeros * ts))), np.real(np.poly(np.exp(poles * ts)))
        k = (np.polyval(num, 0.0) / np.polyval(den, 0.0)) / (np.polyval(nz, 1.0) / np.polyval(dz, 1.0))
        return k * nz, dz
    import scipy.signal as signal

    scipy_method = {"zoh": "zoh", "tustin": "bilinear", "forward_euler": "euler", "backward_euler": "backward_diff"}[
        method
    ]
    bz, az, _ = signal.cont2discrete((num, den), ts, method=scipy_method)
    bz, az = _strip(np.ravel(bz)), _strip(np.ravel(az))
    return bz / az[0], az / az[0]


# ============================================================================ netc, once per sample


@functools.cache
def circuit(path):
    import netc

    return netc.load(str(path))


@functools.cache
def model(path):
    import netc

    return netc.compile(circuit(path))


@functools.cache
def transfer(path, source, signal):
    import netc

    tfs = netc.transfer_functions(circuit(path), inputs=[source], outputs=[signal])
    assert len(tfs) == 1, f"asked for one transfer function {source} -> {signal}, got {len(tfs)}"
    return tfs[0]


def _shape(sample, kind, m):
    n = len(sample.get("states", list(m.states)))
    p = len(sample.get("outputs", list(m.outputs)))
    k = len(sample.get("inputs", list(m.inputs)))
    return {"A": (n, n), "B": (n, k), "C": (p, n), "D": (p, k)}[kind]


def check(sample: Sample, exp: Expectation):
    path, kind, v, where = sample.path, exp.kind, exp.value, f"{sample.name}:{exp.line} {exp.id}"
    if kind in ("states", "inputs", "outputs"):
        assert list(getattr(model(path), kind)) == v, f"{where}: {list(getattr(model(path), kind))} != {v}"
    elif kind in "ABCD":
        m = model(path)
        assert_matrix(getattr(m, kind), v, _shape(sample, kind, m), where)
    elif kind == "x0":
        np.testing.assert_allclose(_dense(model(path).x0), v, rtol=RTOL, atol=ATOL, err_msg=where)
    elif kind == "eliminated":
        got = sorted(e.element for e in model(path).eliminated)
        assert got == sorted(v), f"{where}: eliminated {got}, expected {sorted(v)}"
    elif kind == "poles":
        a = _dense(model(path).A)
        assert_roots(np.linalg.eigvals(a) if a.size else [], v, f"{where} (eigenvalues of A)")
    elif kind == "tf":
        tf = transfer(path, *exp.args)
        assert_rational(tf.num, tf.den, v, where)
        for key in ("poles", "zeros"):
            if key in v:
                assert_roots(getattr(tf, key), v[key], f"{where}: {key}", scale=_rho(v["num"], v["den"]))
    elif kind == "impedance":
        import netc

        z = netc.impedance(circuit(path), *exp.args)
        assert_rational(z.num, z.den, v, where)
    elif kind == "op":
        import netc

        op = netc.operating_point(circuit(path))
        scale = max(1.0, max(abs(x) for x in v.values()))
        for sig, val in v.items():
            np.testing.assert_allclose(
                float(lookup(op, sig)), val, rtol=RTOL, atol=ATOL * scale, err_msg=f"{where}: {sig}"
            )
    elif kind == "rejected":
        import netc

        for sig in v:
            with pytest.raises(netc.NetcError) as info:
                netc.compile(circuit(path), outputs=[sig])
            assert sig.lower() in str(info.value).lower(), f"{where}: the error does not name {sig}: {info.value}"
    elif kind == "c2d":
        import scipy.signal as signal

        method, ts = exp.args
        m = model(path)
        F, G, H, J, _ = signal.cont2discrete((_dense(m.A), _dense(m.B), _dense(m.C), _dense(m.D)), ts, method=method)
        for key, got in (("F", F), ("G", G), ("H", H), ("J", J)):
            if key in v:
                assert_matrix(got, v[key], np.shape(got), f"{where}: {key}")
    elif kind == "c2d-tf":
        source, signal_name, method, ts = exp.args
        tf = transfer(path, source, signal_name)
        bz, az = discretize_tf(tf.num, tf.den, ts, method)
        assert_rational(bz, az, v, where)
    else:  # pragma: no cover - KINDS and check() are kept in step
        raise AssertionError(f"no check for kind {kind!r}")


def _cases():
    for sample in SAMPLES:
        if sample.error is not None:
            yield pytest.param(sample, None, id=f"{sample.name}::PARSE-ERROR")
            continue
        for exp in sample.expectations:
            yield pytest.param(sample, exp, id=f"{sample.name}::{exp.id}")


# ============================================================================ the tests


@pytest.mark.parametrize("sample, exp", list(_cases()))
def test_expectation(sample, exp):
    """One expect line of one sample against netc."""
    if sample.error is not None:
        pytest.fail(str(sample.error), pytrace=False)
    check(sample, exp)


def test_there_are_enough_samples():
    assert len(SAMPLES) >= 20, f"only {len(SAMPLES)} samples in {SAMPLES_DIR}"


@pytest.mark.parametrize("sample", SAMPLES, ids=lambda s: s.name)
def test_sample_is_documented(sample):
    """A title line, then a header comment saying what it is, then at least one expect line."""
    lines = sample.text.splitlines()
    assert lines and lines[0].strip() and not lines[0].startswith("*"), f"{sample.name}: the first line must be a title"
    header = []
    for line in lines[1:]:
        if not line.startswith("*"):
            break
        if not _EXPECT.match(line):
            header.append(line)
    assert len(header) >= 2 and any(len(h.strip("* ")) > 10 for h in header), (
        f"{sample.name}: needs a header comment right after the title (what it is, where it comes from)"
    )
    assert any("source" in h.lower() for h in header), f"{sample.name}: the header must say where it comes from"
    assert sample.error is not None or sample.expectations, f"{sample.name}: no '* expect' line"


@pytest.mark.parametrize("sample", SAMPLES, ids=lambda s: s.name)
def test_sample_expect_lines_parse(sample):
    if sample.error is not None:
        pytest.fail(str(sample.error), pytrace=False)


_ANALYSES = {"tran", "ac", "dc", "op", "noise", "tf", "disto", "pz", "sens"}


def declared_outputs(text):
    out = []
    for line in text.splitlines():
        tok = line.split()
        if not tok or tok[0].lower() not in (".print", ".probe", ".save"):
            continue
        rest = tok[1:]
        if rest and rest[0].lower() in _ANALYSES:
            rest = rest[1:]
        out += [t for t in rest if re.fullmatch(r"[vViI]\([^()]*\)", t)]
    return out


@pytest.mark.parametrize("sample", [s for s in SAMPLES if s.get("outputs") is not None], ids=lambda s: s.name)
def test_expected_outputs_are_the_declared_ones(sample):
    """`expect outputs` is exactly what the netlist's .print/.probe/.save lines declare (the default outputs)."""
    assert declared_outputs(sample.text) == sample.get("outputs")


def _numeric_samples():
    return [s for s in SAMPLES if s.error is None and s.get("A") is not None]


@pytest.mark.parametrize("sample", _numeric_samples(), ids=lambda s: s.name)
def test_expectations_agree_with_each_other(sample):
    """Independent of netc: the expected (A, B, C, D) realize the expected H(s), the poles are eig(A)."""
    n = len(sample.get("states", []))
    k = len(sample.get("inputs", []))
    p = len(sample.get("outputs", []))
    shapes = {"A": (n, n), "B": (n, k), "C": (p, n), "D": (p, k)}
    mats = {}
    for key, shape in shapes.items():
        value = np.asarray(sample.get(key), dtype=float)
        mats[key] = np.zeros(shape) if value.size == 0 else value
        assert mats[key].shape == shape, f"{key} has shape {mats[key].shape}, the names say {shape}"
    if sample.get("x0") is not None:
        assert len(sample.get("x0")) == n
    if sample.get("poles") is not None:
        assert_roots(np.linalg.eigvals(mats["A"]) if n else [], sample.get("poles"), "poles vs eig(A)")
    rng = np.random.default_rng(7)
    for exp in sample.expectations:
        if exp.kind != "tf" or exp.args[1] not in sample.get("outputs", []):
            continue
        i, j = sample.get("outputs").index(exp.args[1]), sample.get("inputs").index(exp.args[0])
        scale = _rho(exp.value["num"], exp.value["den"])
        for _ in range(3):
            s = scale * complex(rng.uniform(-1, 1), rng.uniform(0.2, 1.5))
            h_ss = (
                (mats["C"] @ np.linalg.solve(s * np.eye(n) - mats["A"], mats["B"]) + mats["D"])[i, j]
                if n
                else mats["D"][i, j]
            )
            h_tf = np.polyval(exp.value["num"], s) / np.polyval(exp.value["den"], s)
            assert abs(h_ss - h_tf) <= 1e-9 * max(abs(h_tf), 1e-300) + 1e-12, f"{exp.id} at s={s}: {h_ss} vs {h_tf}"
        for key, poly in (("poles", "den"), ("zeros", "num")):
            if key in exp.value:
                assert_roots(np.roots(exp.value[poly]), exp.value[key], f"{exp.id}: {key} vs roots of {poly}")


# ---------------------------------------------------------------------------- the parser itself

GOOD = """title
* a header
* expect states: ["v_C1", "i_L1"]
* expect A: [[-1.0, -1.0], [1.0, -2.0]]
* expect B: [[], []]
* expect tf V1 v(1,2): {"num": [1.0, 0.0], "den": [1.0, 3.0, 2.0], "poles": [[-1, 0], [-2, 0]]}
* expect impedance 1 0: {"num": [1, 3, 2], "den": [1, 0]}
* expect op: {"v(2)": 0.5, "i(V1)": -0.5}
* expect c2d zoh 1.0: {"F": [[0.5]], "G": [[0.25]]}
* expect c2d-tf V1 v(2) matched 0.5: {"num": [1, -0.5], "den": [1, -0.9]}
* expected to be ignored: this is prose, not an expect line
R1 1 2 1k
"""


def test_parser_reads_every_kind():
    found = parse_expectations(GOOD, "good.cir")
    assert [e.id for e in found] == [
        "states",
        "A",
        "B",
        "tf-V1-v(1,2)",
        "impedance-1-0",
        "op",
        "c2d-zoh-1.0",
        "c2d-tf-V1-v(2)-matched-0.5",
    ]
    assert found[0].value == ["v_C1", "i_L1"] and found[0].line == 3
    assert found[3].value["poles"] == [-1 + 0j, -2 + 0j]
    assert found[6].args == ("zoh", 1.0)
    assert found[2].value == [[], []]


@pytest.mark.parametrize(
    "line, why",
    [
        ("* expect A [[1]]", "expected '* expect KIND [ARGS]: JSON'"),
        ("* expect Q: [1]", "unknown kind 'Q'"),
        ("* expect A: [[1, 2], [3]]", "different lengths"),
        ("* expect A: [[1, 2], [3, x]]", "invalid JSON"),
        ('* expect states: ["v_C1", 3]', "list of strings"),
        ('* expect tf V1: {"num": [1], "den": [1, 1]}', "takes 2 argument(s)"),
        ('* expect tf V1 v(2): {"num": [1]}', "missing key(s) ['den']"),
        ('* expect tf V1 v(2): {"num": [1], "den": [2, 1]}', "monic"),
        ('* expect tf V1 v(2): {"num": [1], "den": [1, 1], "gain": 1}', "unknown key(s) ['gain']"),
        ("* expect poles: [[-1, 0, 0]]", "[re, im] pair"),
        ("* expect x0: [0, NaN]", "not a finite number"),
        ('* expect c2d zoh -1: {"F": [[1]], "G": [[1]]}', "positive number"),
        ('* expect c2d-tf V1 v(2) heun 1: {"num": [1], "den": [1]}', "unknown discretization method"),
        ("* expect op:", "nothing after the colon"),
    ],
)
def test_parser_reports_malformed_lines(line, why):
    with pytest.raises(ExpectationError) as info:
        parse_expectations(f"title\n* header\n{line}\n", "bad.cir")
    message = str(info.value)
    assert message.startswith("bad.cir:3: malformed expect line:"), message
    assert why in message, message
    assert line.strip() in message, message


def test_parser_reports_repeated_expectations():
    with pytest.raises(ExpectationError, match=r"dup.cir:3: repeated expectation 'A' \(first on line 2\)"):
        parse_expectations("t\n* expect A: [[1]]\n* expect A: [[2]]\n", "dup.cir")


def test_a_malformed_sample_fails_its_own_case_only(tmp_path):
    bad = tmp_path / "bad.cir"
    bad.write_text("title\n* header: source somewhere\n* expect A: [[1, 2], [3]]\nR1 1 0 1\n")
    sample = parse_sample(bad)
    assert sample.expectations == [] and "bad.cir:3" in str(sample.error)


def test_comparison_helpers():
    assert_roots([-1 + 1e-8, -1 - 1e-8], [-1, -1], "double root")  # eps^(1/2) is allowed
    with pytest.raises(AssertionError):
        assert_roots([-1.0, -2.0 + 1e-6], [-1, -2], "simple roots are exact")
    assert_rational([1e-17, 1000.0, 1e-13], [1.0, 3000.0, 1e6], {"num": [1000.0, 0.0], "den": [1.0, 3000.0, 1e6]}, "x")
    with pytest.raises(AssertionError):
        assert_rational([1000.0, 1e-3], [1.0, 3000.0, 1e6], {"num": [1000.0, 0.0], "den": [1.0, 3000.0, 1e6]}, "x")
    bz, az = discretize_tf([10.0, 5.0], [1.0, 0.1], 1.0, "matched")
    np.testing.assert_allclose(az, [1.0, -math.exp(-0.1)])
    np.testing.assert_allclose(np.polyval(bz, 1.0) / np.polyval(az, 1.0), 50.0)
