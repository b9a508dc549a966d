"""The ``--symbolic``, ``--ideal-limit`` and ``--closed-form`` options the commands share, and their output.

``--symbolic`` alone keeps every R, L, C, K, controlled-source gain and
finite op-amp gain a symbol, a value written with ``.param`` parameters in
the independent parameters it reads (``R`` and ``C`` from ``.param R=1k
C=1u``, not ``R1`` and ``C1``); ``--symbolic R1 C1`` (or ``R,tau``) keeps only
those elements and parameters symbols. Each command
adds the symbolic result to its usual output: JSON keys (``"expression"``
and ``"symbols"`` per function, the matrices as strings, ``"closed_form"``)
and text lines after the numeric report. The options need python-flint and
SymPy (``pip install 'netc[symbolic]'``); an expanded H(s), its LaTeX in
the common shapes and its factors' tau, omega_n, zeta and Q are built and
written on python-flint alone, and SymPy is imported only for what is
written with it (other LaTeX, the state space, the nested form, closed
forms).
"""

from __future__ import annotations

__all__ = [
    "add_symbolic_arguments",
    "add_closed_form_arguments",
    "prepare",
    "symbols_of",
    "transfer_extras",
    "transfer_lines",
    "write_symbolic_model",
    "closed_form_of",
    "closed_form_lines",
]


def add_symbolic_arguments(parser, *, limit: bool = True) -> None:
    parser.add_argument(
        "--symbolic",
        nargs="*",
        metavar="NAME",
        help="also give the result in letters: these element and .param names stay symbols "
        "(none listed: every R, L, C, K, controlled-source gain and finite op-amp gain, "
        "values written with parameters in those parameters); needs SymPy",
    )
    if limit:
        parser.add_argument(
            "--ideal-limit",
            action="store_true",
            help="take every finite op-amp gain to infinity first (the op-amp becomes a nullor)",
        )


def symbols_of(args):
    """The names ``--symbolic`` lists (``R1 C1`` or ``R,tau``), None for all of them."""
    names = [name for word in args.symbolic or () for name in word.split(",") if name]
    return names or None


def _require_symbolic() -> None:
    """A usage error when python-flint or SymPy is not installed (looked up, not imported)."""
    from importlib.util import find_spec

    from netc.console import UsageError

    missing = [name for module, name in (("flint", "python-flint"), ("sympy", "SymPy")) if find_spec(module) is None]
    if missing:
        raise UsageError(f"--symbolic and --closed-form need {' and '.join(missing)}: pip install 'netc[symbolic]'")


def prepare(args, circuit):
    """The circuit the command works on: with --ideal-limit, every finite op-amp made ideal."""
    if getattr(args, "symbolic", None) is not None or getattr(args, "closed_form", False):
        _require_symbolic()
    if getattr(args, "ideal_limit", False):
        from netc.symbolic_api import ideal_limit

        return ideal_limit(circuit, symbols_of(args) if args.symbolic is not None else None)
    return circuit


def _factors(h) -> list:
    from netc.compiler.symbolic.factors import denominator_factors

    return denominator_factors(h) or []


def transfer_extras(h) -> dict:
    """The JSON keys a symbolic function adds: expression, symbols, latex and the factors' tau, omega_n, zeta, Q."""
    from netc.compiler.symbolic.tex import transfer_latex

    data = h.to_json()
    if not h.is_nested and len(h.expression) < 20000:
        data["latex"] = transfer_latex(h)
    data["factors"] = [f.to_json() for f in _factors(h)]
    return data


def transfer_lines(h) -> str:
    """The text lines of a symbolic function: H(s) in letters, then each factor's parameters."""
    lines = [f"{h.symbol}(s) = {h.expression}" + ("   (nested form)" if h.is_nested else "")]
    names = {"tau": "tau", "integrator": "1/(s tau): tau", "omega_n": "omega_n", "zeta": "zeta", "Q": "Q"}
    for factor in _factors(h):
        parameters = ", ".join(f"{names[k]} = {v}" for k, v in factor.texts.items())
        power = f"^{factor.multiplicity}" if factor.multiplicity > 1 else ""
        lines.append(f"  ({factor.text}){power}" + (f": {parameters}" if parameters else ""))
    return "\n".join(lines) + "\n"


def write_symbolic_model(args, circuit, out) -> int:
    """``compile --symbolic``: compile's JSON with the matrices as strings, or the matrices as text."""
    import netc

    from ._common import report_warnings, write_json

    model = netc.symbolic_model(circuit, outputs=args.output, symbols=symbols_of(args))
    report_warnings(model.numeric.diagnostics)
    if args.format == "json":
        write_json(model.to_json(), out)
        return 0
    if args.format not in ("text", "latex"):
        from netc.console import UsageError

        raise UsageError("--symbolic writes --format text, json or latex")
    if args.format == "latex":
        from netc.compiler.symbolic.printing import model_latex

        out.write(model_latex(model))
        return 0
    from netc.compiler.report import model_text

    lines = [model_text(model.numeric), "in letters:"]
    for name, rows in model.matrices().items():
        lines.append(f"{name} = [" + ", ".join("[" + ", ".join(v.expression for v in row) + "]" for row in rows) + "]")
    out.write("\n".join(lines) + "\n")
    return 0


def add_closed_form_arguments(parser) -> None:
    parser.add_argument(
        "--closed-form",
        action="store_true",
        help="also give each response as an expression in t (sums of exponentials and damped sinusoids): "
        "the --step or --impulse response, else the zero-input plus zero-state response from IC= (needs SymPy)",
    )
    add_symbolic_arguments(parser)


def closed_form_of(args, circuit):
    """The closed form the tran options ask for: --step / --impulse, else the total (uic) response."""
    import netc
    from netc.netlist.circuit import Transient

    if args.step:
        kind, source = "step", args.step
    elif args.impulse:
        kind, source = "impulse", args.impulse
    else:
        kind, source = "total", None
        card = circuit.analysis(Transient)
        if not (args.uic or (card is not None and card.uic)):
            from netc.console import UsageError

            raise UsageError("--closed-form gives the response from IC= (add --uic), or use --step SRC / --impulse SRC")
    symbols = () if args.symbolic is None else symbols_of(args)
    return netc.closed_form(circuit, outputs=args.output, kind=kind, source=source, symbols=symbols)


def closed_form_lines(closed) -> str:
    from netc.compiler.symbolic.printing import expression_text

    lines = [f"closed form ({closed.kind.replace('_', '-')} response, t >= 0):"]
    lines += [f"  {signal} = {expression_text(expr)}" for signal, expr in closed.responses.items()]
    lines += [f"  note: {note}" for note in closed.notes]
    return "\n".join(lines) + "\n"
