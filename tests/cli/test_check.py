"""``netc check``: the topology report, JSON, diagnostics on stderr and the exit codes of DESIGN.md."""

import json
import os
import subprocess
import sys

import pytest

from netc.cli import main

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

RC = """rc low-pass with a load
V1 in 0 DC 1 AC 1
R1 in out 1k
C1 out 0 1u
X1 out 0 load
.subckt load a b
Rl a m 10k
Cl m b 1n
.ends
.ac dec 10 1 1meg
.tran 1u 1m
.print ac v(out) i(V1)
"""


@pytest.fixture
def netlist(tmp_path):
    def write(text, name="c.cir"):
        path = tmp_path / name
        path.write_text(text, encoding="utf-8")
        return str(path)

    return write


def test_text_report_lists_nodes_elements_instances_analyses_and_outputs(netlist, capsys):
    assert main(["check", netlist(RC)]) == 0
    out, err = capsys.readouterr()
    assert err == ""
    assert out.splitlines() == [
        "title: rc low-pass with a load",
        "nodes (3): in, out, X1.m",
        "elements (5): 1 voltage source, 2 resistors, 2 capacitors",
        "subcircuit instances (1): X1",
        "analyses: .ac dec 10 1 1e+06; .tran 1e-06 0.001",
        "outputs: v(out), i(V1)",
        "0 warnings, no errors",
    ]


def test_json_report_has_every_flattened_element_with_its_si_value(netlist, capsys):
    assert main(["check", netlist(RC), "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["title"] == "rc low-pass with a load"
    assert data["nodes"] == ["in", "out", "X1.m"]
    assert data["instances"] == ["X1"]
    assert [(e["name"], e["kind"], e["nodes"], e["value"]) for e in data["elements"]] == [
        ("V1", "vsource", ["in", "0"], 1.0),
        ("R1", "resistor", ["in", "out"], 1000.0),
        ("C1", "capacitor", ["out", "0"], 1e-6),
        ("X1.Rl", "resistor", ["out", "X1.m"], 1e4),
        ("X1.Cl", "capacitor", ["X1.m", "0"], 1e-9),
    ]
    assert data["analyses"][0] == {"type": "ac", "variation": "dec", "points": 10, "fstart": 1.0, "fstop": 1e6}
    assert data["outputs"] == ["v(out)", "i(V1)"]
    assert data["diagnostics"] == []


def test_warnings_go_to_stderr_and_into_the_json(netlist, capsys):
    path = netlist("t\nV1 1 0 1\nR1 1 0 10M\n")
    assert main(["check", path, "--format", "json"]) == 0
    out, err = capsys.readouterr()
    assert f"{path}:3:8: warning: R1: '10M' is 0.01" in err
    [diagnostic] = json.loads(out)["diagnostics"]
    assert {k: diagnostic[k] for k in ("severity", "file", "line", "column")} == {
        "severity": "warning", "file": path, "line": 3, "column": 8}  # fmt: skip
    assert diagnostic["message"].startswith("R1:") and diagnostic["hint"]


def test_rejected_netlist_exits_1_with_positioned_errors_and_nothing_on_stdout(netlist, capsys):
    path = netlist("t\nV1 1 0 1\nR1 1 0\nS1 1 0 2 0 smod\n")
    assert main(["check", path]) == 1
    out, err = capsys.readouterr()
    assert out == ""
    assert f"{path}:3:7: error: R1: expected a value after the two nodes" in err
    assert f"{path}:4:1: error: S1: voltage-controlled switches are non-linear; netc compiles linear circuits" in err


def test_json_of_a_rejected_netlist_writes_nothing_on_stdout(netlist, capsys):
    assert main(["check", netlist("t\nV1 1 0 1\nV2 1 0 2\nR1 1 0 1\n"), "--format", "json"]) == 1
    out, err = capsys.readouterr()
    assert out == "" and "V1 and V2 form a loop of voltage sources" in err


def test_missing_file_exits_1(capsys):
    assert main(["check", "/nonexistent/netc.cir"]) == 1
    out, err = capsys.readouterr()
    assert out == "" and "no such file" in err


def test_command_line_misuse_exits_2(capsys):
    with pytest.raises(SystemExit) as exited:
        main(["check"])
    assert exited.value.code == 2
    with pytest.raises(SystemExit) as exited:
        main(["check", "x.cir", "--format", "yaml"])
    assert exited.value.code == 2


def test_dc_floating_nodes_are_reported(netlist, capsys):
    assert main(["check", netlist("t\nV1 1 0 1\nC1 1 2 1u\nC2 2 0 1u\n")]) == 0
    assert "no DC path to ground (the operating point is undefined): 2" in capsys.readouterr().out


def run(args, stdin=None):
    return subprocess.run([sys.executable, "-m", "netc", *args], input=stdin, capture_output=True, text=True,
                          cwd=ROOT, timeout=60, env={**os.environ, "PYTHONPATH": ROOT})  # fmt: skip


def test_standard_input_is_read_for_a_dash():
    done = run(["check", "-"], stdin=RC)
    assert done.returncode == 0 and done.stdout.startswith("title: rc low-pass with a load")


def test_hostile_netlists_never_print_a_traceback():
    for text in ["t\nR1 1 0 {__import__('os').system('echo hi')}\n", "t\n" + "{" * 10000 + "\n", "\x00\xff\n+\n",
                 "t\n.subckt a p\nX1 p a\n.ends\nX1 1 a\n", "t\n.param a={b} b={a}\nR1 1 0 {a}\n"]:  # fmt: skip
        done = run(["check", "-"], stdin=text)
        assert done.returncode == 1, text
        assert done.stdout == "" and "Traceback" not in done.stderr and "error:" in done.stderr
        assert "internal error" not in done.stderr


def test_stdin_positions_name_stdin():
    done = run(["check", "-"], stdin="t\nV1 1 0 1\nR1 1 0\n")
    assert done.stderr.startswith("<stdin>:3:7: error: R1:")


SAMPLES = sorted(f for f in os.listdir(os.path.join(ROOT, "samples")) if f.endswith(".cir")) if os.path.isdir(
    os.path.join(ROOT, "samples")) else []  # fmt: skip


@pytest.mark.parametrize("name", SAMPLES)
def test_every_course_sample_checks_cleanly(name, capsys):
    assert main(["check", os.path.join(ROOT, "samples", name)]) == 0
    out, err = capsys.readouterr()
    assert err == "" and out.startswith("title: ")


MALFORMED = {
    "unknown_element": "t\nV1 1 0 1\nY1 1 0 2\n",
    "unknown_letter": "t\nV1 1 0 1\n%x 1 0 2\n",
    "diode": "t\nV1 1 0 1\nD1 1 0 dmod\n",
    "table": "t\nV1 1 0 1\nR1 1 0 1\nE1 2 0 table {v(1)} = (0,0) (1,1)\n",
    "missing_value": "t\nV1 1 0 1\nR1 1 0\n",
    "bad_value": "t\nV1 1 0 1\nR1 1 0 abc+1\n",
    "unbalanced_brace": "t\nV1 1 0 1\nR1 1 0 {1+2\n",
    "nested_brace": "t\nV1 1 0 1\nR1 1 0 {1+{2}}\n",
    "unbalanced_paren": "t\nV1 1 0 1\nR1 1 0 {(1+2}\n",
    "unterminated_quote": "t\nV1 1 0 1\nR1 1 0 '1+2\n",
    "code_in_expression": "t\nV1 1 0 1\nR1 1 0 {__import__('os').system('ls')}\n",
    "attribute_access": "t\nV1 1 0 1\nR1 1 0 {pi.real}\n",
    "unknown_function": "t\nV1 1 0 1\nR1 1 0 {eval(1)}\n",
    "division_by_zero": "t\nV1 1 0 1\nR1 1 0 {1/0}\n",
    "undefined_param": "t\nV1 1 0 1\nR1 1 0 {rr}\n",
    "param_cycle": "t\n.param a={b} b={a}\nV1 1 0 1\nR1 1 0 {a}\n",
    "undefined_subckt": "t\nV1 1 0 1\nX1 1 0 nothing\n",
    "pin_mismatch": "t\n.subckt s a b\nR1 a b 1\n.ends\nV1 1 0 1\nX1 1 s\n",
    "recursive_subckt": "t\n.subckt s a\nX1 a s\n.ends\nV1 1 0 1\nX1 1 s\n",
    "mutual_recursion": "t\n.subckt a p\nX1 p b\n.ends\n.subckt b p\nX1 p a\n.ends\nV1 1 0 1\nX1 1 a\n",
    "missing_ends": "t\n.subckt s a\nR1 a 0 1\nV1 1 0 1\n",
    "stray_ends": "t\nV1 1 0 1\nR1 1 0 1\n.ends\n",
    "source_loop": "t\nV1 1 0 1\nV2 1 0 2\nR1 1 0 1\n",
    "shorted_source": "t\nV1 1 1 1\nR1 1 0 1\n",
    "current_cutset": "t\nI1 0 1 1\nI2 1 2 1\nR1 2 0 1\n",
    "no_ground": "t\nV1 1 2 1\nR1 1 2 1\n",
    "floating_part": "t\nV1 1 0 1\nR1 1 0 1\nR2 5 6 1\nR3 6 5 1\n",
    "duplicate_name": "t\nV1 1 0 1\nR1 1 0 1\nR1 1 0 2\n",
    "bad_control": "t\nV1 1 0 1\nR1 1 0 1\nF1 2 0 R1 2\nR2 2 0 1\n",
    "coupling_to_itself": "t\nV1 1 0 1\nR1 1 2 1\nL1 2 0 1m\nL2 2 0 1m\nK1 L1 l1 0.5\n",
    "coupling_to_resistor": "t\nV1 1 0 1\nR1 1 2 1\nL1 2 0 1m\nK1 L1 R1 0.5\n",
    "unknown_directive": "t\nV1 1 0 1\nR1 1 0 1\n.frobnicate\n",
    "func": "t\nV1 1 0 1\nR1 1 0 1\n.func f(x) {x}\n",
    "bad_tran": "t\nV1 1 0 1\nR1 1 0 1\n.tran 0 1m\n",
    "bad_ac": "t\nV1 1 0 1\nR1 1 0 1\n.ac dec 10 0 1k\n",
    "unknown_output_node": "t\nV1 1 0 1\nR1 1 0 1\n.print v(7)\n",
    "include_missing": "t\nV1 1 0 1\nR1 1 0 1\n.include /nonexistent/x.inc\n",
    "include_device": "t\nV1 1 0 1\nR1 1 0 1\n.include /dev/zero\n",
    "continuation_first": "t\n+ R1 1 0 1\nV1 1 0 1\n",
    "empty": "title only\n",
    "endc_without_control": "t\nV1 1 0 1\nR1 1 0 1\n.endc\n",  # an unclosed .control runs to the end, as in ngspice
}


def _bomb():
    lines = ["bomb", ".subckt l0 a\nR1 a 0 1\n.ends"]
    for level in range(1, 11):
        lines.append(f".subckt l{level} a\n" + "\n".join(f"X{k} a l{level - 1}" for k in range(10)) + "\n.ends")
    return "\n".join(lines) + "\nV1 1 0 1\nX1 1 l10\n"


MALFORMED["subckt_bomb"] = _bomb()


@pytest.mark.parametrize("name", sorted(MALFORMED))
def test_malformed_netlist_exits_1_with_a_positioned_error_and_no_output(name, netlist, capsys):
    path = netlist(MALFORMED[name], name=f"{name}.cir")
    assert main(["check", path]) == 1
    out, err = capsys.readouterr()
    assert out == ""
    errors = [line for line in err.splitlines() if ": error: " in line]
    assert errors and all(line.startswith(f"{path}:") for line in errors), err
    assert "Traceback" not in err and "internal error" not in err
