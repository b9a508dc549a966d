"""The model commands are one ``netc.*`` call plus formatting, so every error they print keeps its position.

The rule, read from each command module's imports (those inside functions
too): a command may import the public API (``netc``), the face's own
modules (``netc.cli``, ``netc.results``, ``netc.plots``, its sibling
commands), the renderers (``netc.compiler.report``, ``netc.compiler.exporters``)
and ``netc.netlist.values`` to read the SPICE numbers of its command line;
nothing else of ``netc.compiler``, ``netc.solvers`` or ``netc.netlist``, and not
``netc.api``/``netc.realize_api`` behind the public names.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from tests.cli.running import run

ROOT = Path(__file__).resolve().parents[2]
COMMANDS = ("tf", "impedance", "twoport", "thevenin", "realize", "ode", "discretize", "compile", "op", "ac", "tran")
ALLOWED = (
    "netc.console",
    "netc.results",
    "netc.plots",
    "netc.commands",
    "netc.compiler.report",
    "netc.compiler.exporters",
)
ALLOWED_EXACTLY = ("netc", "netc.netlist.values")
SAMPLES = ROOT / "samples"
TWO_OUTPUTS = SAMPLES / "course_parallel_rlc.cir"  # .print v(1) i(L1), one source I1


def _imports(path: Path) -> set[str]:
    """Every netc module the file imports, relative imports resolved inside netc.commands."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom):
            module = "netc.commands" + ("." + node.module if node.module else "") if node.level else node.module
            if module == "netc":  # from netc import x: x is a submodule or an API name
                found |= {
                    f"netc.{alias.name}" if alias.name in ("api", "realize_api") else "netc" for alias in node.names
                }
            else:
                found.add(module)
    return {name for name in found if name == "netc" or name.startswith("netc.")}


def _allowed(module: str) -> bool:
    return module in ALLOWED_EXACTLY or any(module == a or module.startswith(a + ".") for a in ALLOWED)


@pytest.mark.parametrize("command", COMMANDS)
def test_a_command_calls_the_api_and_formats(command):
    imports = _imports(ROOT / "netc" / "commands" / f"{command}.py")
    assert "netc" in imports
    assert sorted(m for m in imports if not _allowed(m)) == []


def test_the_rule_sees_what_it_forbids(tmp_path):
    bad = tmp_path / "bad.py"
    bad.write_text("def run():\n    from netc.compiler import impedance\n    from netc import realize_api\n")
    assert sorted(m for m in _imports(bad) if not _allowed(m)) == ["netc.compiler", "netc.realize_api"]


# Regression: these errors were printed without FILE:LINE:COL (impedance called the compiler directly,
# ode and the realize API were not located, discretize's choice of one function neither). An error about
# a command-line argument (a node, a source, a signal that the circuit lacks) is not about the netlist:
# it points at the argument, not at FILE:1:1.


def test_argument_errors_point_at_the_argument(capsys):
    status, out, err = run(capsys, "impedance", TWO_OUTPUTS, "nonode")
    assert status == 1 and out == ""
    assert err.startswith("netc: NODE nonode: there is no node 'nonode'\n    hint: ")
    status, out, err = run(capsys, "impedance", TWO_OUTPUTS, "1", "--sense", "9")
    assert status == 1 and err.startswith("netc: --sense 9: there is no node '9'")
    status, out, err = run(capsys, "compile", TWO_OUTPUTS, "--output", "v(9)")
    assert status == 1 and out == "" and err.startswith("netc: --output v(9): there is no node '9'")
    assert f"{TWO_OUTPUTS}:1:1" not in err


def test_ode_errors_are_positioned_with_a_usable_hint(capsys):
    status, out, err = run(capsys, "ode", TWO_OUTPUTS)
    assert status == 1 and out == ""
    assert err.splitlines() == [
        f"{TWO_OUTPUTS}:1:1: error: the circuit has 2 output signals (v(1), i(L1)): choose one",
        "    hint: give --output SIG (output=), e.g. --output v(1)",
    ]


def test_realize_and_discretize_errors_are_positioned(capsys):
    status, _, err = run(capsys, "realize", TWO_OUTPUTS, "--form", "controllable", "--input", "V9", "--output", "v(1)")
    assert status == 1 and err.startswith("netc: --input V9: 'V9' is not an independent source")
    status, _, err = run(capsys, "discretize", TWO_OUTPUTS, "--ts", "1m", "--method", "matched")
    assert status == 1 and err.startswith(f"{TWO_OUTPUTS}:1:1: error: 2 transfer functions")
