"""No code execution and no surprise file access: the classic escapes, devices, pipes and the sandbox.

Every escape is written so that, were any of it run as Python, it would
create a sentinel file; each must be a positioned error and the sentinel
must not exist afterwards. Python's own ``eval`` and ``exec`` are replaced
by traps while the netlists are read, to show that the evaluator never
reaches them.
"""

from __future__ import annotations

import builtins
import os
import stat

import pytest

import netc
from netc.cli import main
from netc.netlist.diagnostics import LimitError, NetlistError

TAIL = "V1 1 0 1\nR1 1 0 1k\n"

#: escapes, with SENTINEL standing for the path of the file they would create
ESCAPES = [
    "__import__('os').system('touch SENTINEL')",
    '__import__("os").system("touch SENTINEL")',
    "__import__",
    "__builtins__",
    "__class__",
    "_",
    "().__class__.__bases__[0].__subclasses__()",
    "(1).__class__",
    "a.b.c",
    "open('SENTINEL', 'w')",
    'eval(\'open("SENTINEL", "w")\')',
    'exec(\'open("SENTINEL", "w")\')',
    "compile('1', 'x', 'eval')",
    "getattr(1, 'real')",
    "globals()",
    "vars()",
    "lambda: open('SENTINEL', 'w')",
    "(lambda x: x)(1)",
    "[open('SENTINEL', 'w') for x in (1,)]",
    "sum(x for x in (1, 2))",
    "{x: 1 for x in (1,)}",
    'f\'{open("SENTINEL", "w")}\'',
    "'{0.__class__}'.format(1)",
    "'%s' % 1",
    "1 if 1 else 0",
    "x := 1",
    "1; open('SENTINEL', 'w')",
    "os.system('touch SENTINEL')",
    "\\x5f_import__('os')",
    "@",
    "`touch SENTINEL`",
    "$(touch SENTINEL)",
]

#: every place a netlist holds an expression, with EXPR standing for it
PLACES = [
    "t\n" + TAIL + "R2 1 0 {EXPR}\n",
    "t\n.param p={EXPR}\n" + TAIL,
    "t\n.subckt s a params: r=1\nR1 a 0 {r}\n.ends\n" + TAIL + "X1 1 s params: r={EXPR}\n",
    "t\n" + TAIL + ".tran {EXPR} 1m\n",
]


@pytest.fixture
def no_python_evaluation(monkeypatch):
    netc.parse("t\n" + TAIL + "R2 1 0 {2*1k}\n")  # import the modules and build the parsers first (imports use exec)

    def trap(*args, **kwargs):
        raise AssertionError("Python's eval or exec was called")

    monkeypatch.setattr(builtins, "eval", trap)
    monkeypatch.setattr(builtins, "exec", trap)


@pytest.mark.parametrize("place", range(len(PLACES)))
@pytest.mark.parametrize("escape", ESCAPES)
def test_escape_runs_nothing_and_is_a_positioned_error(escape, place, tmp_path, no_python_evaluation):
    sentinel = tmp_path / "pwned"
    expression = escape.replace("SENTINEL", str(sentinel))
    text = PLACES[place].replace("EXPR", expression)
    with pytest.raises(NetlistError) as caught:
        netc.parse(text, filename="escape.cir")
    assert not sentinel.exists()
    lines = text.split("\n")
    row = next(k for k, line in enumerate(lines, 1) if expression in line)
    start = lines[row - 1].index(expression) + 1
    errors = caught.value.errors
    assert errors, caught.value
    for diagnostic in errors:
        span = diagnostic.span
        # the error points into the braces that hold the escape (or at the start of its card)
        assert span.file == "escape.cir" and span.line == row
        assert span.column == 1 or start - 1 <= span.column <= start + len(expression), diagnostic.format()


@pytest.mark.parametrize("quote", ["'{}'", "{{{}}}"])
def test_quoted_and_braced_expressions_are_the_same_interpreter(quote, tmp_path, no_python_evaluation):
    sentinel = tmp_path / "pwned"
    card = "R2 1 0 " + quote.format(f'__import__("os").system("touch {sentinel}")')
    with pytest.raises(NetlistError) as caught:
        netc.parse("t\n" + TAIL + card + "\n")
    assert not sentinel.exists() and caught.value.errors[0].span.line == 4


def test_huge_exponents_are_floating_point_and_finish():
    # left to right as ngspice reads it: (9^9)^9 = 9^81, a float, not Python's 9**(9**9) integer
    assert netc.parse("t\n" + TAIL + "R2 1 0 {9**9**9}\n").element("R2").resistance == pytest.approx(9.0**81)
    with pytest.raises(NetlistError) as caught:
        netc.parse("t\n" + TAIL + "R2 1 0 {9**(9**9)}\n")
    [diagnostic] = caught.value.errors
    assert (diagnostic.span.line, diagnostic.span.column) == (4, 9) and "overflow" in diagnostic.message
    with pytest.raises(NetlistError):
        netc.parse("t\n" + TAIL + "R2 1 0 {10^10^10^10}\n")  # (1e100)^10^10 overflows: an error, not a hang


def test_deep_nesting_is_a_limit_error_not_a_crash():
    for expression in (
        "(" * 5000 + "1" + ")" * 5000,
        "-" * 5000 + "1",
        "1" + "^1" * 3000,
        "sqrt(" * 2000 + "1" + ")" * 2000,
    ):
        with pytest.raises(LimitError) as caught:
            netc.parse("t\n" + TAIL + "R2 1 0 {" + expression + "}\n")
        assert caught.value.errors[0].span.line == 4


def test_options_and_initial_conditions_take_no_code_either(tmp_path, no_python_evaluation):
    sentinel = tmp_path / "pwned"
    code = f"__import__('os').system('touch {sentinel}')"
    for card in (f".options reltol={{{code}}}", f".ic v(1)={{{code}}}", f".temp {{{code}}}"):
        with pytest.raises(NetlistError) as caught:
            netc.parse("t\n" + TAIL + card + "\n")
        assert caught.value.errors[0].span.line == 4
    assert not sentinel.exists()


# ---- files: only regular files, and only inside the sandbox when there is one ---------------------


def include_error(tmp_path, target: str, **options):
    main_path = tmp_path / "main.cir"
    main_path.write_text(f"t\n{TAIL}.include {target}\n")
    with pytest.raises(NetlistError) as caught:
        netc.load(main_path, **options)
    [diagnostic] = caught.value.errors
    assert (diagnostic.span.file, diagnostic.span.line, diagnostic.span.column) == (str(main_path), 4, 1)
    return diagnostic.message


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/null", "/dev/urandom", "/dev/tty"])
def test_devices_are_refused_at_the_include_card(device, tmp_path):
    if not os.path.exists(device):
        pytest.skip(f"no {device} here")
    message = include_error(tmp_path, device)
    assert "not a regular file" in message or "cannot open" in message


def test_standard_input_is_not_read_by_an_include(tmp_path):
    if stat.S_ISREG(os.fstat(0).st_mode):
        pytest.skip("standard input is a regular file here")
    for target in ("/dev/stdin", "/proc/self/fd/0"):
        if os.path.exists(target):
            message = include_error(tmp_path, target)
            assert "not a regular file" in message or "cannot open" in message


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_fifo_is_refused_by_lib_too(tmp_path):
    os.mkfifo(tmp_path / "pipe.lib")
    (tmp_path / "main.cir").write_text(f"t\n{TAIL}.lib pipe.lib models\n")
    with pytest.raises(NetlistError) as caught:
        netc.load(tmp_path / "main.cir")
    [diagnostic] = caught.value.errors
    assert diagnostic.span.line == 4 and "not a regular file" in diagnostic.message


@pytest.fixture
def box(tmp_path):
    """A sandbox folder ``box`` beside a secret file, with a link inside pointing out."""
    folder = tmp_path / "box"
    folder.mkdir()
    (tmp_path / "secret.inc").write_text("Rsecret 1 0 1\n")
    (folder / "inside.inc").write_text("Rinside 1 0 1\n")
    os.symlink(tmp_path / "secret.inc", folder / "link.inc")
    os.symlink(tmp_path, folder / "up")
    return folder


@pytest.mark.parametrize(
    "target",
    ["../secret.inc", "ABSOLUTE", "link.inc", "up/secret.inc", "./../box/../secret.inc", "~/secret.inc"],
)
def test_sandbox_refuses_paths_out_of_it_at_the_include_card(target, box, monkeypatch):
    monkeypatch.setenv("HOME", str(box.parent))
    target = target.replace("ABSOLUTE", str(box.parent / "secret.inc"))
    message = include_error(box, target, sandbox=box)
    assert "outside the sandbox folder" in message and target in message


def test_sandbox_refuses_lib_sections_out_of_it(box):
    (box.parent / "models.lib").write_text(".lib typ\nRlib 1 0 1\n.endl\n")
    (box / "main.cir").write_text(f"t\n{TAIL}.lib ../models.lib typ\n")
    with pytest.raises(NetlistError) as caught:
        netc.load(box / "main.cir", sandbox=box)
    assert caught.value.errors[0].span.line == 4 and "outside the sandbox" in caught.value.errors[0].message


def test_sandbox_allows_files_and_links_that_stay_inside(box):
    os.symlink(box / "inside.inc", box / "alias.inc")
    (box / "main.cir").write_text(f"t\n{TAIL}.include inside.inc\n.include alias.inc\n")
    with pytest.raises(NetlistError) as caught:  # the same element twice: read twice, then a duplicate name
        netc.load(box / "main.cir", sandbox=box)
    assert "Rinside: the name is already used" in caught.value.errors[0].message
    (box / "main.cir").write_text(f"t\n{TAIL}.include alias.inc\n")
    assert netc.load(box / "main.cir", sandbox=box).has_element("Rinside")


def test_cli_sandbox_option_refuses_at_the_include_card(box, capsys):
    (box / "main.cir").write_text(f"t\n{TAIL}.include ../secret.inc\n")
    assert main(["compile", str(box / "main.cir"), "--sandbox", str(box)]) == 1
    out, err = capsys.readouterr()
    assert out == "" and err.startswith(f"{box / 'main.cir'}:4:1: error: '../secret.inc' is outside the sandbox folder")
    assert main(["compile", str(box / "main.cir")]) == 0  # without the sandbox it is read
