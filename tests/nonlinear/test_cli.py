"""``netc op`` on non-linear circuits (text with a device table, JSON with ngspice's vectors, warnings and
errors on stderr), the linear commands' one refusal per device kind, and ``netc batch``."""

import json
from pathlib import Path

import pytest

from tests.cli.running import run
from tests.nonlinear.reference import operating_point
from tests.support import ngspice

SAMPLES = Path(__file__).resolve().parents[2] / "samples" / "nonlinear"
CE = SAMPLES / "ce_amplifier.cir"


def test_op_text_lists_the_signals_then_each_device(capsys):
    status, out, err = run(capsys, "op", CE)
    assert status == 0 and err == ""
    lines = out.splitlines()
    assert lines[0].startswith("v(in) ") and any(line.startswith("v(Q1#b) ") for line in lines)
    block = out.split("devices:\n", 1)[1].splitlines()
    assert block[0] == "  Q1 (BJT, model qsmall): active"
    assert block[1].startswith("    currents into the terminals: collector 0.0013065")
    assert block[2].startswith("    ic = 0.0013065") and "cpi = 3.15447" in block[2] and " F" in block[2]


def test_op_json_is_a_flat_map_with_internal_nodes_and_device_vectors(capsys):
    status, out, _ = run(capsys, "op", CE, "--format", "json")
    data = json.loads(out)
    assert status == 0 and all(isinstance(v, float) for v in data.values())
    assert {"v(c)", "i(VCC)", "v(Q1#c)", "v(Q1#b)", "v(Q1#e)"} <= set(data)
    vectors = [k for k in data if k.startswith("@")]
    fixed = [f"@q1[{v}]" for v in ("ic", "ib", "gm", "gpi", "gmu", "go", "cpi", "cmu")]
    assert vectors[: len(fixed)] == fixed  # DESIGN.md's first, then ngspice's others
    assert {"@q1[ie]", "@q1[vbe]", "@q1[vbc]", "@q1[gx]", "@q1[cbx]", "@q1[csub]", "@q1[qbe]", "@q1[p]"} <= set(data)
    assert data["@q1[ic]"] == pytest.approx(0.0013065266344579175, rel=1e-9)


#: a deck with every device kind, both polarities, series resistances and capacitances
EVERY_KIND = """every kind
VDD vdd 0 5
VG g 0 1.5
VN n 0 -2
M1 vdd g 0 0 NM W=10u L=1u AD=1p AS=1p
M2 n g vdd vdd PM W=10u L=1u AD=1p AS=1p PD=4u
.model NM NMOS VTO=0.7 KP=100u CBD=1f CBS=2f RD=10 RS=5 TOX=1e-8 CGSO=1e-10 CGDO=1e-10 LAMBDA=0.02 GAMMA=0.4
.model PM PMOS VTO=-0.7 KP=50u CJ=1e-4 CJSW=1e-10 RD=10 RS=5 TOX=1e-8 CGSO=1e-10 LAMBDA=0.02
RB vdd b 100k
Q1 vdd b e 0 QN
RE e 0 1k
.model QN NPN IS=1e-15 BF=100 VAF=50 RB=100 RC=10 RE=1 CJE=1p CJC=1p CJS=1p TF=1n VTF=2 XTF=1 ISS=1e-16
Q2 n b vdd QP
.model QP PNP IS=1e-15 BF=50 RC=5 RE=2000 CJS=1p TF=1n
J1 vdd j 0 JN
RJ j n 1meg
.model JN NJF VTO=-2 BETA=1e-3 CGS=1p CGD=1p RD=10 RS=10 LAMBDA=0.01
D1 e k DN
RK k 0 10k
.model DN D IS=1e-14 CJO=1p RS=1 TT=1n
.end
"""


@pytest.mark.ngspice
@pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")
def test_op_json_gives_ngspices_device_vectors_of_every_kind(tmp_path, capsys):
    path = tmp_path / "every.cir"
    path.write_text(EVERY_KIND)
    status, out, _ = run(capsys, "op", path, "--format", "json")
    data = json.loads(out)
    vectors = [key for key in data if key.startswith("@")]
    wanted = {"@m1[vdsat]", "@m1[von]", "@m1[vgs]", "@m1[vds]", "@m1[vbs]", "@m1[cbd]", "@m1[ibd]", "@m1[is]"}
    wanted |= {"@m2[gbd]", "@m2[qgs]", "@q1[ie]", "@q1[vbe]", "@q1[vbc]", "@q1[gx]", "@q1[gdsub]", "@j1[ig]"}
    wanted |= {"@j1[is]", "@d1[vd]", "@d1[charge]", "@d1[p]", "@q2[p]", "@m2[p]", "@j1[p]", "@m1[cbdsw0]"}
    assert status == 0 and wanted <= set(vectors)
    theirs = operating_point(EVERY_KIND, vectors)
    for key in vectors:
        floor = 1e-15 if key.split("[")[1][0] in "ig" else 1e-24
        assert data[key] == pytest.approx(theirs[key], rel=1e-6, abs=floor), key


def test_model_warnings_go_to_stderr_at_their_parameters(tmp_path, capsys):
    path = tmp_path / "d.cir"
    path.write_text("d\nV1 1 0 5\nR1 1 2 1k\nD1 2 0 dm\n.model dm D(IS=1e-14 KF=1e-16 Iave=200m)\n")
    status, out, err = run(capsys, "op", path)
    assert status == 0 and out.startswith("v(1)")
    assert f"{path}:5:22: warning: .model dm: diode parameter KF is ignored (noise only)" in err
    assert f"{path}:5:31: warning: .model dm: unknown diode parameter IAVE is ignored (as ngspice does)" in err


def test_a_model_netc_cannot_reproduce_exits_1_with_the_error_at_its_parameter(tmp_path, capsys):
    path = tmp_path / "m.cir"
    path.write_text("m\nV1 1 0 5\nR1 1 2 1k\nM1 2 1 0 0 mm\n.model mm NMOS(LEVEL=49 VERSION=3.3.0)\n")
    status, out, err = run(capsys, "op", path)
    assert status == 1 and out == ""
    assert f"{path}:5:16: error: .model mm: MOSFET LEVEL=49 (BSIM3) is not supported: netc computes level 1" in err
    assert "Traceback" not in err


def test_no_operating_point_exits_1_with_a_positioned_error_and_no_traceback(tmp_path, capsys):
    path = tmp_path / "n.cir"
    path.write_text("no solution\nR1 1 0 1k\nB1 0 1 I=1m + 1m*v(1)*v(1)\n")
    status, out, err = run(capsys, "op", path, "--format", "json")
    assert status == 1 and out == ""
    assert f"{path}:3:1: error: the DC operating point did not converge: tried Newton" in err
    assert "Traceback" not in err


def test_batch_op_on_a_non_linear_deck(tmp_path, capsys):
    folder = tmp_path / "lab"
    folder.mkdir()
    (folder / "diode.cir").write_text((SAMPLES / "diode_bias.cir").read_text())
    status, _, _ = run(capsys, "batch", folder, "--out", tmp_path / "out", "--analyses", "op", "--jobs", "1")
    result = json.loads((tmp_path / "out" / "diode.cir.json").read_text())
    assert status == 0 and result["status"] == "ok"
    assert result["op"]["@d1[id]"] == pytest.approx(0.004264721019443068, rel=1e-12)
