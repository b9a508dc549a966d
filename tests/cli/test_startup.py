"""Start-up: a command imports what it needs, so a small circuit's answer is not spent loading libraries.

Each check runs a fresh interpreter (``python -m netc ...`` through
``runpy``, as a user does) and reads ``sys.modules`` after the command has
finished: SymPy, numba and matplotlib cost a few hundred milliseconds each
and only ``--symbolic``, circuits with semiconductor devices and ``--plot``
need them; python-flint (the symbolic path's polynomials) is for
``--symbolic`` alone too.
"""

from __future__ import annotations

import importlib
import json
import pkgutil
import subprocess
import sys

import pytest

RC = "rc low-pass\nV1 1 0 DC 1 AC 1\nR1 1 2 1k\nC1 2 0 1u\n.end\n"
HEAVY = ("sympy", "flint", "numba", "matplotlib")

#: prints the heavy modules and the netc modules given in argv[1] (comma separated) that a command imported
PROBE = """\
import contextlib, io, json, runpy, sys
watched = sys.argv[1].split(",")
sys.argv = ["netc", *sys.argv[2:]]
with contextlib.redirect_stdout(io.StringIO()):
    try:
        runpy.run_module("netc", run_name="__main__")
    except SystemExit as exit:
        status = exit.code
print(json.dumps({"status": status, "loaded": sorted(m for m in watched if m in sys.modules)}))
"""

#: the same, and the report's lines in "report"
REPORTING_PROBE = PROBE.replace(
    "with contextlib.redirect_stdout(io.StringIO()):", "out = io.StringIO()\nwith contextlib.redirect_stdout(out):"
).replace('"loaded": sorted', '"report": out.getvalue().splitlines(), "loaded": sorted')


def imported(tmp_path, verb: str, *options: str, watched=HEAVY, probe: str = PROBE) -> dict:
    """Run ``python -m netc VERB rc.cir OPTIONS`` (the RC low-pass) in a fresh process: its status and the
    ``watched`` modules it loaded (and its report, with ``REPORTING_PROBE``)."""
    deck = tmp_path / "rc.cir"
    deck.write_text(RC)
    command = [sys.executable, "-c", probe, ",".join(watched), verb, str(deck), *options]
    result = subprocess.run(command, capture_output=True, text=True, cwd=tmp_path, timeout=120)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout.splitlines()[-1])


def test_import_netc_loads_no_sympy_numba_or_matplotlib():
    code = f"import sys, netc\nprint(sorted(m for m in {HEAVY!r} if m in sys.modules))"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert result.stdout.strip() == "[]"


LINEAR_COMMANDS = [
    ["tf"],
    ["compile"],
    ["op"],
    ["ac", "--sweep", "dec 5 1 1e4"],
    ["tran", "--tstep", "1m", "--tstop", "5m"],
]


@pytest.mark.parametrize("command", LINEAR_COMMANDS, ids=lambda command: command[0])
def test_a_linear_circuit_s_command_loads_no_sympy_numba_or_matplotlib(tmp_path, command):
    assert imported(tmp_path, *command) == {"status": 0, "loaded": []}


#: modules of numpy's submodules that SciPy's array-API layer asks numpy for and a linear command never uses
UNUSED_NUMPY = ["numpy.f2py.f2py2e", "numpy.testing._private.utils", "numpy.char", "numpy.strings"]


@pytest.mark.parametrize("command", LINEAR_COMMANDS, ids=lambda command: command[0])
def test_a_linear_command_runs_none_of_numpy_s_unused_submodules(tmp_path, command):
    """SciPy asks numpy for f2py, testing, char...; the command line's deferral (`netc.unused_numpy`)
    hands them out unrun."""
    watched = [*UNUSED_NUMPY, "scipy.sparse"]
    probe = PROBE.replace(
        "sorted(m for m in watched if m in sys.modules)",
        "sorted(m for m in watched if m in sys.modules and type(sys.modules[m]).__name__ != '_LazyModule')",
    )
    assert imported(tmp_path, *command, watched=watched, probe=probe) == {"status": 0, "loaded": ["scipy.sparse"]}


def test_a_deferred_numpy_submodule_runs_on_first_use():
    """After the deferral, numpy.testing, numpy.char and numpy.f2py are whole modules at their first use."""
    code = (
        "import netc.unused_numpy, sys\nnetc.unused_numpy.defer()\nimport numpy as np, scipy.sparse\n"
        "assert type(sys.modules['numpy.testing']).__name__ == '_LazyModule'\n"
        "np.testing.assert_allclose(np.polynomial.polynomial.polyval(2.0, [1, 2, 3]), 17.0)\n"
        "assert np.char.upper('ab') == 'AB' and 'numpy.testing._private.utils' in sys.modules\n"
        "from numpy.f2py import crackfortran\nprint(crackfortran.__name__)"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0 and result.stdout.strip() == "numpy.f2py.crackfortran", result.stderr


def test_tf_loads_neither_the_other_exporters_nor_the_other_reports_nor_the_linearizer(tmp_path):
    """A transfer function is printed by the transfer report: the model, ODE and discrete renderers, the
    file exporters (npz, mat, matlab, modelica, latex) and, for a linear circuit, the linearizer stay unloaded."""
    others = [f"netc.compiler.exporters.{name}" for name in ("npz", "mat", "matlab", "modelica", "latex")]
    others += [f"netc.compiler.report.{name}" for name in ("discrete", "kalman", "ode")]
    others += ["netc.compiler.linearize"]
    assert imported(tmp_path, "tf", watched=others) == {"status": 0, "loaded": []}


def test_a_command_imports_its_own_command_module_only(tmp_path):
    """The parser of one run is that command's: the other sixteen modules in netc.commands stay unloaded."""
    from netc.cli import COMMANDS

    modules = [f"netc.commands.{module}" for module in COMMANDS.values()]
    assert imported(tmp_path, "tf", watched=modules) == {"status": 0, "loaded": ["netc.commands.tf"]}


@pytest.mark.parametrize(
    "package", ["netc", "netc.compiler", "netc.compiler.report", "netc.compiler.exporters", "netc.solvers"]
)
def test_no_name_imported_on_first_use_is_also_a_submodule(package):
    """Importing a submodule binds its name on the package, so a lazy attribute of that name would change meaning."""
    module = importlib.import_module(package)
    submodules = {info.name for info in pkgutil.iter_modules(module.__path__)}
    assert not submodules & set(getattr(module, "_LAZY", {}))


def test_symbolic_loads_flint_and_nothing_else_heavy(tmp_path):
    """The probe itself can fail: ``--symbolic`` does load python-flint (and neither numba nor matplotlib)."""
    pytest.importorskip("sympy")
    pytest.importorskip("flint")
    loaded = imported(tmp_path, "tf", "--symbolic")
    assert loaded["status"] == 0 and "flint" in loaded["loaded"] and not {"numba", "matplotlib"} & set(loaded["loaded"])


@pytest.mark.parametrize("command", [["tf"], ["impedance", "2"]], ids=["tf", "impedance"])
def test_symbolic_text_reports_load_no_sympy(tmp_path, command):
    """H(s) or Z(s) in letters with its factor's tau is built and written on python-flint alone."""
    pytest.importorskip("sympy")
    pytest.importorskip("flint")
    found = imported(tmp_path, *command, "--symbolic", probe=REPORTING_PROBE)
    assert found["status"] == 0 and found["loaded"] == ["flint"]
    assert "  (C1*R1*s + 1): tau = C1*R1" in found["report"]  # the factor line is in the report


def _ladder(sections: int) -> str:
    cards = "".join(f"R{k} n{k - 1} n{k} 1k\nC{k} n{k} 0 1u\n" for k in range(1, sections + 1))
    return f"rc ladder\nV1 n0 0 AC 1\n{cards}.print ac v(n{sections})\n.end\n"


#: each deck's node for ``impedance`` and its netlist
SYMBOLIC_DECKS = {"rc": ("2", RC), "ladder10": ("n1", _ladder(10))}

#: a symbolic H(s) and Z(s) through the API, with the JSON keys ``--format json`` adds (the "latex" key among them)
API_PROBE = """\
import json, sys, netc
from netc.commands._symbolic import transfer_extras
circuit = netc.load(sys.argv[1])
h = netc.symbolic_transfer_functions(circuit)[-1]  # the last output: v(2), v(n10)
z = netc.symbolic_impedance(circuit, sys.argv[2])
keys = sorted(set(transfer_extras(h)) & set(transfer_extras(z)))
print(json.dumps({"keys": keys, "loaded": [m for m in ("scipy", "sympy") if m in sys.modules]}))
"""


@pytest.mark.parametrize("deck", SYMBOLIC_DECKS)
def test_a_symbolic_answer_and_its_json_keys_load_neither_scipy_nor_sympy(tmp_path, deck):
    """The self-check solves the numeric MNA with numpy, the LaTeX of an expanded H(s) is written on python-flint:
    H(s) and Z(s) of an RC circuit and of a 10-section ladder, in a fresh process, load neither SciPy nor SymPy."""
    pytest.importorskip("sympy")
    pytest.importorskip("flint")
    node, text = SYMBOLIC_DECKS[deck]
    path = tmp_path / f"{deck}.cir"
    path.write_text(text)
    result = subprocess.run([sys.executable, "-c", API_PROBE, str(path), node], capture_output=True, text=True,
                            cwd=tmp_path, timeout=120, check=True)  # fmt: skip
    found = json.loads(result.stdout.splitlines()[-1])
    assert found["loaded"] == [] and {"expression", "symbols", "factors"} <= set(found["keys"])
    assert ("latex" in found["keys"]) is (deck == "rc")  # the ladder's letters are past the length LaTeX is written to


@pytest.mark.parametrize("deck", SYMBOLIC_DECKS)
@pytest.mark.parametrize("command", ["tf", "impedance"])
def test_symbolic_json_reports_load_no_sympy(tmp_path, deck, command):
    """``--format json`` adds "latex" without SymPy; the numeric report beside the letters is the numeric
    compiler's, which loads SciPy (and only it)."""
    pytest.importorskip("sympy")
    pytest.importorskip("flint")
    node, text = SYMBOLIC_DECKS[deck]
    path = tmp_path / f"{deck}.cir"
    path.write_text(text)
    arguments = [command, str(path), *([node] if command == "impedance" else []), "--symbolic", "--format", "json"]
    command_line = [sys.executable, "-c", REPORTING_PROBE, "sympy,flint,numba,matplotlib", *arguments]
    result = subprocess.run(command_line, capture_output=True, text=True, cwd=tmp_path, timeout=120, check=True)
    found = json.loads(result.stdout.splitlines()[-1])
    assert found["status"] == 0 and found["loaded"] == ["flint"]
    data = json.loads("\n".join(found["report"]))
    entry = data["transfer_functions"][-1] if command == "tf" else data
    assert entry["expression"] and (("latex" in entry) is (deck == "rc"))


@pytest.mark.parametrize("command", [["tf", "--format", "json"], ["impedance", "2", "--format", "json"]])
def test_the_numeric_reports_load_neither_flint_nor_sympy(tmp_path, command):
    assert imported(tmp_path, *command, watched=("sympy", "flint")) == {"status": 0, "loaded": []}


#: what ``import netc`` may load of netc.netlist: the diagnostics and limits its public exceptions and options are
LIGHT_NETLIST = ["netc.netlist", "netc.netlist.diagnostics", "netc.netlist.lazy", "netc.netlist.limits"]


def _loaded_after(code: str) -> dict:
    """Run ``code`` in a fresh interpreter: the numeric libraries, lark and netc.netlist modules it loaded."""
    probe = (
        f"{code}\nimport json, sys\n"
        "print(json.dumps({'libraries': sorted(m for m in ('numpy', 'scipy', 'lark', 'networkx') if m in sys.modules),"
        " 'netlist': sorted(m for m in sys.modules if m.startswith('netc.netlist'))}))"
    )
    result = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=120, check=True)
    return json.loads(result.stdout.splitlines()[-1])


def test_import_netc_reads_no_netlist_module_and_no_numeric_library():
    """The public names are imported on first use: ``import netc`` costs its exceptions and nothing else."""
    assert _loaded_after("import netc") == {"libraries": [], "netlist": LIGHT_NETLIST}


def test_dir_lists_the_names_imported_on_first_use():
    import netc

    assert set(netc.__all__) <= set(dir(netc)) and {"api", "realize_api", "__version__"} <= set(dir(netc))


def test_the_first_use_of_a_public_name_imports_it():
    found = _loaded_after("import netc\nassert netc.parse('t\\nR1 1 0 1\\n').elements[0].name == 'R1'")
    assert "scipy" not in found["libraries"] and "netc.netlist.circuit" in found["netlist"]
    found = _loaded_after("import netc\nassert callable(netc.realize_api.ode) and netc.StateSpace.__name__")
    assert "scipy" in found["libraries"]


@pytest.mark.parametrize("option", ["--help", "--version"])
def test_help_and_version_read_no_netlist_module(option):
    code = (
        f"import contextlib, io, runpy, sys\nsys.argv = ['netc', {option!r}]\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    try:\n        runpy.run_module('netc', run_name='__main__')\n    except SystemExit:\n        pass"
    )
    assert _loaded_after(code) == {"libraries": [], "netlist": LIGHT_NETLIST}


def test_check_loads_neither_numpy_nor_scipy(tmp_path):
    """``check`` reads and reports the netlist, which needs no numeric library (numpy is imported for coupled
    coils' energy test only, and by the JSON writer)."""
    watched = ["numpy", "scipy", "networkx"]
    assert imported(tmp_path, "check", watched=watched) == {"status": 0, "loaded": []}
    assert imported(tmp_path, "check", "--format", "json", watched=watched) == {"status": 0, "loaded": ["numpy"]}


def test_check_of_coupled_coils_still_tests_their_energy(tmp_path):
    """The lazily imported numpy still runs: three coils coupled by k = -0.9 pairwise store negative energy."""
    deck = tmp_path / "coils.cir"
    deck.write_text("coils\nI1 0 1 1\nL1 1 0 1m\nL2 2 0 1m\nL3 3 0 1m\nR2 2 0 1\nR3 3 0 1\n"
                    "K12 L1 L2 -0.9\nK13 L1 L3 -0.9\nK23 L2 L3 -0.9\n.end\n")  # fmt: skip
    result = subprocess.run(
        [sys.executable, "-m", "netc", "check", str(deck)], capture_output=True, text=True, timeout=120
    )
    assert result.returncode == 0 and "not positive" in result.stderr, result.stderr


def test_ac_loads_no_model_compiler(tmp_path):
    """An AC sweep solves the MNA equations frequency by frequency: the state-space compiler (state
    selection, minimality, transfer functions) stays unloaded, unless the no-AC-value warning needs its words."""
    compiler = ["netc.compiler.compilation", "netc.compiler.functions", "netc.compiler.lti.model"]
    compiler += ["netc.compiler.states.reduction"]
    assert imported(tmp_path, "ac", "--sweep", "dec 5 1 1e4", watched=compiler) == {"status": 0, "loaded": []}
    quiet = tmp_path / "quiet.cir"
    quiet.write_text(RC.replace(" AC 1", ""))
    command = [sys.executable, "-m", "netc", "ac", str(quiet), "--sweep", "dec 1 1 10"]
    result = subprocess.run(command, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0 and "no source has an AC value (V1)" in result.stderr, result.stderr


#: a diode rectifier: a circuit with devices, whose ``op`` and ``tran`` load numba and its cached kernels
RECTIFIER = (
    "rectifier\nV1 1 0 SIN(0 5 1k)\nR1 1 2 100\nD1 2 3 dmod\nC1 3 0 10u\nR2 3 0 1k\n"
    ".model dmod d(is=1e-14 cjo=2p)\n.end\n"
)

#: prints the compiled entry points a command called from Python (numba's dispatcher compiles or loads one
#: from its cache at its first call from Python; the functions it calls come inside its own library)
ENTRY_PROBE = """\
import contextlib, io, json, runpy, sys
from numba.core.dispatcher import Dispatcher
called, compile_for_args = [], Dispatcher._compile_for_args
def recorded(self, *args, **kws):
    called.append(f"{self.py_func.__module__}.{self.py_func.__name__}")
    return compile_for_args(self, *args, **kws)
Dispatcher._compile_for_args = recorded
sys.argv = ["netc", *sys.argv[1:]]
with contextlib.redirect_stdout(io.StringIO()):
    try:
        runpy.run_module("netc", run_name="__main__")
    except SystemExit:
        pass
print(json.dumps({"called": sorted(set(called)), "loaded": sorted(m for m in sys.modules if m.startswith("netc."))}))
"""


def _entry_points(tmp_path, *arguments: str) -> dict:
    deck = tmp_path / "rectifier.cir"
    deck.write_text(RECTIFIER)
    command = [sys.executable, "-c", ENTRY_PROBE, arguments[0], str(deck), *arguments[1:]]
    result = subprocess.run(command, capture_output=True, text=True, cwd=tmp_path, timeout=900)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout.splitlines()[-1])


def test_a_non_linear_transient_calls_one_compiled_entry_point_of_its_own_and_no_linear_transient(tmp_path):
    """Each compiled function Python calls is a library of its own to load from numba's cache: the transient's
    step control, Newton iterations and first matrix are all `advance`'s (the operating point's own entry points
    aside), and the linear transient (`netc.solvers.transient`) stays unloaded."""
    found = _entry_points(tmp_path, "tran", "--tstep", "20u", "--tstop", "2m")
    transient = [name for name in found["called"] if name.startswith("netc.solvers.ntran.")]
    assert transient == ["netc.solvers.ntran.run.advance"], found["called"]
    assert "netc.solvers.transient" not in found["loaded"]
    assert "netc.compiler.nonlinear.kernels.control_voltages" not in found["called"]


def test_a_non_linear_operating_point_loads_no_transient(tmp_path):
    found = _entry_points(tmp_path, "op")
    assert not {"netc.solvers.ntran", "netc.solvers.transient"} & set(found["loaded"])
    assert "netc.solvers.newton.kernels.dc_newton" in found["called"]
    assert "netc.compiler.nonlinear.kernels.control_voltages" not in found["called"]
