"""The command line is one program: ``netc`` and ``python -m netc`` agree, every ``--help`` teaches by example.

The two entry points once disagreed on an exit status: ``UsageError`` lived
in ``netc.cli``, which the commands imported, so a second copy of the module
run as ``__main__`` had a second ``UsageError`` class and misuse came out as
an internal error (1) instead of misuse (2). The commands now share
``netc.console`` with the CLI and never import it.
"""

from __future__ import annotations

import contextlib
import io
import os
import pty
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from netc.cli import COMMANDS, main
from tests.test_layout import import_graph

ROOT = Path(__file__).resolve().parents[2]
RC = "samples/course_first_order_step_rc.cir"
BROKEN = "broken: a resistor without a value\nV1 1 0 AC 1\nR1 1 2\n"


def _netc_script() -> str:
    """The ``netc`` console script installed beside this Python (the environment under test)."""
    beside = Path(sys.executable).with_name("netc")
    found = str(beside) if beside.is_file() else shutil.which("netc")
    if found is None:
        pytest.skip("the netc console script is not installed")
    return found


ENTRY_POINTS = {"netc": lambda: [_netc_script()], "python -m netc": lambda: [sys.executable, "-m", "netc"]}

#: name -> (arguments, standard input, the exit status DESIGN.md fixes, what standard error shows)
# fmt: off
CASES = {
    "success": (["check", RC], None, 0, r"\A\Z"),
    "success from standard input": (["op", "-"], (ROOT / RC).read_text(), 0, r"\A\Z"),
    "a bad netlist": (["check", "broken.cir"], None, 1, r"^broken\.cir:3:\d+: error: "),
    "a missing file": (["compile", "no/such/file.cir"], None, 1, r"^error: no such file: no/such/file\.cir$"),
    "misuse found by argparse": (["tf", RC, "--no-such-option"], None, 2,
                                 r"^usage: netc tf [\s\S]*^netc tf: error: unrecognized arguments: --no-such-option$"),
    "misuse found by the command": (["compile", RC, "--format", "nope"], None, 2, r"^netc compile: error: unknown --format"),
    "misuse in batch": (["batch", RC, "--out", "results", "--jobs", "0"], None, 2, r"^netc batch: error: --jobs"),
    "--help": (["--help"], None, 0, r"\A\Z"),
    "a command's --help": (["batch", "--help"], None, 0, r"\A\Z"),
    "--version": (["--version"], None, 0, r"\A\Z"),
}
# fmt: on


@pytest.fixture
def workdir(tmp_path):
    (tmp_path / "samples").symlink_to(ROOT / "samples")
    (tmp_path / "broken.cir").write_text(BROKEN)
    return tmp_path


def _run(entry: str, arguments: list[str], stdin: str | None, cwd: Path) -> tuple[int, str, str]:
    done = subprocess.run([*ENTRY_POINTS[entry](), *arguments], input=stdin, cwd=cwd, capture_output=True,
                          text=True, timeout=120, env={**os.environ, "NETC_DEBUG": ""})  # fmt: skip
    return done.returncode, done.stdout, done.stderr


@pytest.mark.parametrize("case", CASES)
def test_netc_and_python_m_netc_give_the_same_status_and_output(case, workdir):
    arguments, stdin, status, shown = CASES[case]
    script, module = (_run(entry, arguments, stdin, workdir) for entry in ENTRY_POINTS)
    assert script == module
    code, out, err = script
    assert code == status and re.search(shown, err, flags=re.M), err
    assert (out == "") == (status != 0)  # a rejected netlist or misuse writes nothing to standard output


def test_commands_and_the_cli_module_never_import_each_other():
    graph = import_graph()
    command = lambda name: name == "netc.commands" or name.startswith("netc.commands.")  # noqa: E731
    assert [(a, b) for a, b in graph.edges if "netc.cli" in (a, b) and (command(a) or command(b))] == []
    assert graph.has_edge("netc.cli", "netc.console") and graph.has_edge("netc.commands._common", "netc.console")


def test_binary_output_is_never_written_to_a_terminal(workdir):
    leader, follower = pty.openpty()
    try:
        for entry in ENTRY_POINTS:
            done = subprocess.run([*ENTRY_POINTS[entry](), "compile", RC, "--format", "npz"], cwd=workdir,
                                  stdout=follower, stderr=subprocess.PIPE, text=True, timeout=120)  # fmt: skip
            assert done.returncode == 2 and "is binary: give -o FILE" in done.stderr
    finally:
        os.close(leader)
        os.close(follower)


def test_a_reader_that_stops_early_gets_no_traceback_and_the_status_stays(workdir):
    ladder = workdir / "ladder.cir"  # 200 sections: about a megabyte of JSON, far more than a pipe holds
    ladder.write_text(
        "ladder\nV1 n0 0 AC 1\n" + "".join(f"R{k} n{k} n{k + 1} 1k\nC{k} n{k + 1} 0 1n\n" for k in range(200))
    )
    for entry in ENTRY_POINTS:
        command = shlex.join([*ENTRY_POINTS[entry](), "compile", str(ladder), "--format", "json"])
        done = subprocess.run(["bash", "-c", f"{command} | true; echo status ${{PIPESTATUS[0]}}"], cwd=workdir,
                              capture_output=True, text=True, timeout=120)  # fmt: skip
        assert done.stdout == "status 0\n" and done.stderr == ""


def _help(*argv: str) -> str:
    """What ``netc ARGV... --help`` prints."""
    text = io.StringIO()
    with contextlib.redirect_stdout(text), contextlib.suppress(SystemExit):
        main([*argv, "--help"])
    return text.getvalue()


def _examples() -> list[tuple[str, str]]:
    """``(command, example)`` for each line of each command's ``examples:`` section of ``--help``."""
    found = []
    for name in COMMANDS:
        _, _, section = _help(name).partition("\nexamples:\n")
        found += [(name, line.strip()) for line in section.splitlines() if line.startswith("  ")]
    return found


def test_every_command_has_examples_of_itself_in_its_help():
    examples = _examples()
    for name in COMMANDS:
        mine = [line for command, line in examples if command == name]
        assert len(mine) >= 2, name
        assert all(re.search(rf"(^|\| )netc {name}( |$)", line) for line in mine), (name, mine)
    for _, line in examples:
        for sample in re.findall(r"samples/[\w./]+", line):
            assert (ROOT / sample).is_file(), line


def _runnable(line: str) -> bool:
    """Examples that need only the samples: no placeholder files or folders, no cluster, no redirection."""
    words = shlex.split(line.split("#")[0])
    named = [w for w in words if w.endswith((".cir", "/")) or w.startswith("labs")]
    return ">" not in words and "--scheduler" not in words and all(w.startswith("samples/") for w in named)


@pytest.mark.parametrize("line", [line for _, line in _examples() if _runnable(line)])
def test_each_example_in_a_help_runs(line, workdir, monkeypatch, capsys):
    monkeypatch.chdir(workdir)
    command = line.split("#")[0]
    if command.startswith("cat "):
        source, _, command = command[len("cat ") :].partition(" | ")
        monkeypatch.setattr(sys, "stdin", io.StringIO(Path(source.strip()).read_text()))
    argv = shlex.split(command)
    assert argv[0] == "netc"
    status = main(argv[1:])
    captured = capsys.readouterr()
    written = [argv[k + 1] for k, word in enumerate(argv[:-1]) if word in ("-o", "--plot")]
    assert status == 0, captured.err
    if written:  # an example that writes a file prints nothing else (unless asked) and says where on stderr
        assert all((workdir / name).is_file() for name in written)
    else:
        assert captured.out, captured.err
