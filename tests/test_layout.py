"""The shape of the package: one import graph without circles, small modules, a tree clean under ruff.

The graph is read from the source (every ``import`` and ``from ... import``,
including those inside functions, which are imports all the same), over the
modules as installed (``netc.netlist...``, ``netc.compiler...``).
"""

from __future__ import annotations

import ast
import shutil
import subprocess
from pathlib import Path

import networkx as nx
import pytest

ROOT = Path(__file__).resolve().parents[1]
#: installed package name -> folder in the repository (pyproject.toml's package-dir)
STAGES = {
    "netc": ROOT / "netc",
    "netc.netlist": ROOT / "netlist",
    "netc.compiler": ROOT / "compiler",
    "netc.solvers": ROOT / "solvers",
}
LONGEST_MODULE = 500


def _modules() -> dict[str, Path]:
    found = {}
    for package, folder in STAGES.items():
        for path in folder.rglob("*.py"):
            parts = path.relative_to(folder).with_suffix("").parts
            if parts[-1] == "__init__":
                parts = parts[:-1]
            found[".".join((package, *parts))] = path
    return found


def _imports(name: str, path: Path, modules: dict[str, Path]) -> set[str]:
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    targets = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            candidates = [module, *(f"{module}.{alias.name}" for alias in node.names)]
        elif isinstance(node, ast.Import):
            candidates = [alias.name for alias in node.names]
        else:
            continue
        targets |= {c for c in candidates if c in modules and c != name}
    return targets


def import_graph() -> nx.DiGraph:
    modules = _modules()
    graph = nx.DiGraph()
    graph.add_nodes_from(modules)
    for name, path in modules.items():
        graph.add_edges_from((name, target) for target in _imports(name, path, modules))
    return graph


def test_the_graph_sees_every_stage():
    graph = import_graph()
    assert graph.has_edge("netc.compiler.mna.assemble", "netc.compiler.mna.stamps")
    assert graph.has_edge("netc.solvers.transient", "netc.solvers.hold")


def test_the_import_graph_has_no_circles():
    graph = import_graph()
    # a package importing its own submodules is not a circle: only module-to-module edges count
    modules = graph.subgraph(n for n in graph if not _modules()[n].name == "__init__.py")
    circles = sorted(sorted(c) for c in nx.simple_cycles(modules))
    assert circles == []


def test_the_stages_import_only_earlier_stages():
    order = {"netc.netlist": 0, "netc.compiler": 1, "netc.solvers": 2}
    stage = lambda name: next((order[s] for s in order if name == s or name.startswith(s + ".")), 3)  # noqa: E731
    backward = [(a, b) for a, b in import_graph().edges if stage(b) > stage(a)]
    assert backward == []


def test_no_module_is_over_500_lines():
    long = {name: n for name, path in _modules().items() if (n := len(path.read_text().splitlines())) > LONGEST_MODULE}
    assert long == {}


@pytest.mark.skipif(shutil.which("ruff") is None, reason="ruff is not installed")
def test_the_tree_is_clean_under_ruff():
    check = subprocess.run(["ruff", "check", "--quiet", "."], cwd=ROOT, capture_output=True, text=True)
    assert check.returncode == 0, check.stdout + check.stderr
    form = subprocess.run(["ruff", "format", "--check", "--quiet", "."], cwd=ROOT, capture_output=True, text=True)
    assert form.returncode == 0, form.stdout + form.stderr
