"""Parse trees of ``spice.lark`` to records: element cards by their kind's fields, directives one method each.

(The non-linear cards' methods are in `netc.netlist.nonlinear_cards`.)

An element card's alias in ``spice.lark`` is its kind's name, and its
record is built from that kind's fields in `netc.netlist.kinds` (nodes,
references, values with their quantities, ``name=value`` parameters), so a
new kind needs no method here; independent sources read their DC, AC and
waveform parts, and ``X`` cards their pins and parameters.
Values on element and analysis cards are read the way ngspice reads card
values (`netc.netlist.values.read_number`), with warnings for the classic traps;
values of ``.param``, ``.subckt`` and ``X`` parameters are expressions, as in
ngspice's numparam. Positions come from the tokens through the card's
source map. `netc.netlist.syntax` imports this module, and lark with it, on the
first card that `netc.netlist.fastpath` does not read.
"""

from __future__ import annotations

import math
import re

from lark import Token, v_args

from .diagnostics import Diagnostic, NetlistError, warning
from .expressions import Expression, parse_expression
from .kinds import KIND_NAMED, ElementKind, Param
from .lark_errors import spaced_unit
from .limits import Limits
from .nonlinear_cards import NonlinearCards
from .options import KNOWN_OPTIONS
from .preprocess import Card
from .records import (
    AC_SWEEPS,
    ANALYSIS_WORDS,
    WAVEFORMS,
    AcCard,
    DcCard,
    ElementCard,
    EndlCard,
    EndsCard,
    GlobalCard,
    IcCard,
    IncludeCard,
    LibCard,
    OpCard,
    OptionsCard,
    OutputsCard,
    ParamCard,
    ParamDef,
    SubcktCard,
    TempCard,
    TitleCard,
    TranCard,
    Value,
    WaveformCard,
)  # fmt: skip
from .source_params import Found
from .values import out_of_range, read_number, value_warnings

__all__ = ["CardTransformer", "card_value"]

_IDENTIFIER = re.compile(r"[a-zA-Z_][a-zA-Z0-9_]*")
#: the input of a LAPLACE source: v(node) or v(node, node)
_LAPLACE_INPUT = re.compile(r"\s*v\(\s*([^\s,()]+)\s*(?:,\s*([^\s,()]+)\s*)?\)\s*", re.IGNORECASE)
_OUTPUT_KINDS = {letter + form for letter in "vi" for form in ("", "db", "m", "p", "r", "i")}
_FIELD_OF = {"dc": "dc", "ac": "ac_magnitude", "wave": "waveform"}


def card_value(token: Token, card: Card, quantity: str | None, head: str, diagnostics: list[Diagnostic],
               limits: Limits) -> Value:  # fmt: skip
    """Read a value token of a card: a number, an expression, or a parameter's name.

    Warnings about traps go to ``diagnostics``.

    Raises
    ------
    NetlistError
        At the token when it is not a value.
    """
    text = str(token)
    if token.type == "VALUE":
        number = read_number(text)
        span = card.span_at(token.start_pos)
        if number is None:
            raise NetlistError.at(
                span,
                f"{head}: cannot read {text!r} as a value",
                f"ngspice does not read it as one number; for an expression write {{{text}}}",
            )
        if not math.isfinite(number.value):
            raise NetlistError.at(span, f"{head}: {out_of_range(text)}", "check the exponent and the scale factor")
        for message, hint in value_warnings(number, text, quantity):
            diagnostics.append(warning(span, f"{head}: {message}", hint))
        return number.value
    if token.type in ("BRACED", "QUOTED"):
        return _expression(text[1:-1], token.start_pos + 1, card, head, diagnostics, limits)
    if not _IDENTIFIER.fullmatch(text):
        raise NetlistError.at(
            card.span_at(token.start_pos),
            f"{head}: {text!r} is neither a value nor a parameter name",
            f"write an expression in braces: {{{text}}}",
        )
    return _expression(text, token.start_pos, card, head, diagnostics, limits)


def _expression(text: str, offset: int, card: Card, head: str, diagnostics: list[Diagnostic], limits: Limits):
    expression = parse_expression(text, lambda k: card.span_at(offset + k), limits=limits, what=f"{head}: ")
    diagnostics.extend(expression.warnings)
    return expression


def _token_type(text: str) -> str:
    """The terminal of ``spice.lark`` a word of a card would be."""
    if text[0] == "{":
        return "BRACED"
    if text[0] == "'":
        return "QUOTED"
    return "VALUE" if re.match(r"[+-]?\.?\d", text) else "NAME"


def _takes(kind: ElementKind) -> str:
    """What ``name=value`` parameters a card of ``kind`` takes, for a hint."""
    if not kind.params:
        return f"{kind.letter} cards take no name=value parameters"
    return f"{kind.letter} cards take " + ", ".join(f"{p.name.upper()}=" for p in kind.params)


def _unquote(text: str) -> str:
    return text[1:-1] if len(text) >= 2 and text[0] == text[-1] and text[0] in "'\"" else text


@v_args(meta=True)
class CardTransformer(NonlinearCards):
    """Build the record of one card; warnings go to ``diagnostics``.

    Call ``CardTransformer(card, diagnostics, limits).transform(tree)``; ``extra``
    holds a source's keyword parameters, which `netc.netlist.source_params`
    took out of the card before it was parsed.
    """

    def __init__(self, card: Card, diagnostics: list[Diagnostic], limits: Limits, extra: tuple[Found, ...] = ()):
        super().__init__()
        self.extra = extra
        self.card = card
        self.diagnostics = diagnostics
        self.limits = limits
        self.head = card.text.split(None, 1)[0]

    # ---- helpers -------------------------------------------------------
    def _span(self, token: Token):
        return self.card.span_at(token.start_pos)

    def _value(self, token: Token, quantity: str | None) -> Value:
        return card_value(token, self.card, quantity, self.head, self.diagnostics, self.limits)

    def _param_value(self, token: Token) -> Expression:
        """A parameter value is an expression, with or without braces (ngspice numparam)."""
        text = str(token)
        if token.type in ("BRACED", "QUOTED"):
            return _expression(text[1:-1], token.start_pos + 1, self.card, self.head, self.diagnostics, self.limits)
        return _expression(text, token.start_pos, self.card, self.head, self.diagnostics, self.limits)

    def _fail(self, token: Token, message: str, hint: str | None = None):
        raise NetlistError.at(self._span(token), f"{self.head}: {message}", hint)

    def _element(self, kind: ElementKind, name, nodes, fields=(), refs=()):
        where = (self.card.file, self.card.line, self.card.column)
        return ElementCard(kind.name, str(name), tuple(nodes), tuple(fields), tuple(refs), where)

    def __default__(self, data, children, meta):
        """An element card without a method of its own is read by its kind's fields (`netc.netlist.kinds`)."""
        kind = KIND_NAMED.get(data)
        if kind is None or kind.instance:
            return super().__default__(data, children, meta)
        return self._source(kind, children) if kind.source else self._card(kind, children)

    # ---- small rules -----------------------------------------------------
    def node(self, meta, children):
        return str(children[0])

    name = node

    def path(self, meta, children):
        return _unquote(str(children[0]))

    def value(self, meta, children):
        return children[0]

    def instance_param(self, meta, children):
        return (children[0], children[1])

    def param_def(self, meta, children):
        name, token = children
        return ParamDef(str(name).lower(), self._param_value(token), self._span(name))

    def parameters(self, meta, children):
        return tuple(c for c in children if isinstance(c, ParamDef))

    def waveform_kind(self, meta, children):
        return children[0]

    def wave_arg(self, meta, children):
        return tuple(children) if len(children) == 2 else children[0]

    def option_value(self, meta, children):
        return children[0]

    # ---- elements --------------------------------------------------------
    def _card(self, kind: ElementKind, children):
        """The record of a card laid out as ``kind.fields`` (nodes, references, keywords, values), then ``name=value`` parameters."""
        name, *rest = children
        nodes, refs, values = [], [], []
        given = iter([c for c in rest if not isinstance(c, tuple)])
        for field in kind.fields:
            item = next(given, None)
            if item is None:  # the grammar leaves out only optional fields, at the end
                break
            if field.role == "node":
                nodes.append(item)
            elif field.role == "ref":
                refs.append((field.attribute, item))
            elif field.role == "value":
                values.append((field.attribute, self._value(item, field.quantity)))
        for key, value in (c for c in rest if isinstance(c, tuple)):
            param = next((p for p in kind.params if p.name == key.lower()), None)
            if param is None:
                self._fail(key, f"parameter {str(key)!r} is not supported", _takes(kind))
            read = self._value(value, param.quantity)
            if param.ignored:
                self.diagnostics.append(warning(self._span(key), f"{self.head}: {param.ignored}; ignored"))
            else:
                values.append((param.attribute, read))
        return self._element(kind, name, nodes, values, refs)

    def resistor(self, meta, children):
        """``Rname n+ n- [value] [model] params``: a bare name alone is the model's or a parameter's, decided
        when the hierarchy is flattened; with two words the name is the model (either order, as ngspice)."""
        kind = KIND_NAMED["resistor"]
        name, n1, n2, *rest = children
        words = [c for c in rest if not isinstance(c, tuple)]
        fields = []
        if len(words) == 2:
            spaced = spaced_unit(self.card.text, words[1])
            if spaced is not None:  # "4.7 k": a unit, not a model's name (ngspice would look for model k)
                raise NetlistError.at(self.card.span_at(spaced[0]), f"{self.head}: {spaced[1]!r} has a space between "
                                      f"the value and its unit", f"remove the space: write {spaced[2]}")  # fmt: skip
            value, model = words if words[1].type == "NAME" or words[0].type != "NAME" else words[::-1]
            if model.type != "NAME":
                self._fail(
                    model,
                    f"unexpected {str(model)!r} after the value",
                    "a model name or name=value parameters may follow",
                )
            fields += [("resistance", self._value(value, "resistance")), ("model", str(model))]
        elif words:
            fields.append(("resistance", self._value(words[0], "resistance")))
            if words[0].type == "NAME":
                fields.append(("model_or_value", str(words[0])))
        elif not any(str(key).lower() in ("r", "resistance") for key, _ in (c for c in rest if isinstance(c, tuple))):
            raise NetlistError.at(self.card.span_at(len(self.card.text.rstrip())),
                                  f"{self.head}: expected a value after the two nodes")  # fmt: skip
        for key, value in (c for c in rest if isinstance(c, tuple)):
            param = next((p for p in kind.params if p.name == key.lower()), None)
            if param is None:
                self._fail(key, f"parameter {str(key)!r} is not supported", _takes(kind))
            fields.append((param.attribute, self._value(value, param.quantity)))
        return self._element(kind, name, (n1, n2), fields)

    def laplace_vcvs(self, meta, children):
        return self._laplace("laplace_vcvs", children)

    def laplace_vccs(self, meta, children):
        return self._laplace("laplace_vccs", children)

    def _laplace(self, kind: str, children):
        """``E/G n+ n- LAPLACE {v(a[, b])} [=] {H(s)}``: the control's nodes, and H(s) as an expression of s."""
        name, n1, n2, keyword, control, transfer = children
        found = _LAPLACE_INPUT.fullmatch(str(control)[1:-1])
        if found is None:
            self._fail(control, "LAPLACE reads one voltage: write {v(node)} or {v(node, node)}",
                       "for a current, sense it across a 0 V source with an F or H source")  # fmt: skip
        nc_pos, nc_neg = found.group(1), found.group(2) or "0"
        expression = _expression(str(transfer)[1:-1], transfer.start_pos + 1, self.card, self.head, self.diagnostics,
                                 self.limits)  # fmt: skip
        return self._element(KIND_NAMED[kind], name, (n1, n2, nc_pos, nc_neg), [("transfer", expression)])

    def line_item(self, meta, children):
        return (children[0], tuple(children[1:]))

    def tline(self, meta, children):
        """A transmission line: its parameters as single values, ``IC=v1,i1,v2,i2`` as V1=, I1=, V2=, I2=."""
        pairs = []
        for child in children[1:]:
            if not isinstance(child, tuple):
                pairs.append(child)
                continue
            key, values = child
            if str(key).lower() == "ic":
                if len(values) > 4:
                    self._fail(values[4], "IC= takes at most four values: v1, i1, v2, i2")
                pairs += [(Token.new_borrow_pos("NAME", n, key), v) for n, v in zip(("v1", "i1", "v2", "i2"), values)]
            elif len(values) > 1:
                self._fail(values[1], f"{str(key).upper()}= takes one value", "only IC= takes a list")
            else:
                pairs.append((key, values[0]))
        return self._card(KIND_NAMED["tline"], [children[0], *pairs])

    def _source(self, kind: ElementKind, children):
        quantity = kind.fields[-1].quantity
        name, n1, n2, *parts = children
        fields: dict[str, object] = {}
        for part in parts:
            if isinstance(part, Token):
                part = ("dc", part, part)
            kind_of_part, where = part[0], part[-1]
            if _FIELD_OF[kind_of_part] in fields:
                self.diagnostics.append(
                    warning(self._span(where), f"{self.head}: {kind_of_part.upper()} given twice; the last one counts")
                )
            if kind_of_part == "dc":
                fields["dc"] = self._value(part[1], quantity)
            elif kind_of_part == "ac":
                magnitude, phase = part[1], part[2]
                fields["ac_magnitude"] = 1.0 if magnitude is None else self._value(magnitude, quantity)
                fields["ac_phase"] = 0.0 if phase is None else self._value(phase, None)
            else:
                fields["waveform"] = part[1]
        for param, offset, values in self.extra:
            fields.update(self._keyword_param(param, offset, values))
        if "z0" in fields and "port" not in fields:
            self.diagnostics.append(warning(self.card.span, f"{self.head}: z0 without portnum makes no port; ignored"))
            del fields["z0"]
        port = fields.get("port")
        if type(port) is float and (port != int(port) or port <= 0):
            self.diagnostics.append(warning(self.card.span, f"{self.head}: portnum {port:g} is not a port number (a whole "
                                            "number from 1); an ordinary source, as in ngspice"))  # fmt: skip
            del fields["port"]
        return self._element(kind, name, (n1, n2), fields.items())

    def _keyword_param(self, param: Param, offset: int, values: tuple[tuple[str, int], ...]) -> dict:
        """The field a source's keyword parameter sets (`netc.netlist.source_params`), after its warning or error."""
        span = self.card.span_at(offset)
        if param.refused:
            raise NetlistError.at(span, f"{self.head}: {param.refused}")
        if len(values) < param.count[0]:
            raise NetlistError.at(span, f"{self.head}: {param.name} needs a value")
        read = [self._value(Token(_token_type(text), text, start_pos=at), param.quantity) for text, at in values]
        if param.ignored:
            self.diagnostics.append(warning(span, f"{self.head}: {param.ignored}; ignored"))
            return {}
        return {param.attribute: read[0]}

    def dc_part(self, meta, children):
        return ("dc", children[-1], children[0])

    def ac_part(self, meta, children):
        keyword, *values = children
        values = [v for v in values if isinstance(v, Token) and v.type != "EQUAL"]
        return ("ac", values[0] if values else None, values[1] if len(values) > 1 else None, keyword)

    def waveform(self, meta, children):
        keyword, *args = children
        kind = str(keyword).lower()
        if kind not in WAVEFORMS:
            self._fail(keyword, f"{kind.upper()} sources are not supported", "use PULSE, SIN, EXP or PWL")
        cls, least, most = WAVEFORMS[kind]
        positional = [self._value(a, None) for a in args if isinstance(a, Token)]
        named = [(str(k).lower(), self._value(v, "time")) for k, v in (a for a in args if isinstance(a, tuple))]
        if len(positional) < least or (most is not None and len(positional) > most):
            wanted = f"{least} to {most}" if most else f"at least {least}"
            self._fail(keyword, f"{kind.upper()} takes {wanted} values, not {len(positional)}")
        if kind == "pwl":
            if len(positional) % 2:
                self._fail(keyword, "PWL needs time-value pairs, and the last time has no value")
            for key, _ in named:
                if key not in ("r", "td"):
                    self._fail(keyword, f"PWL has no parameter {key!r}", "PWL takes r= and td=")
        elif named:
            self._fail(keyword, f"{kind.upper()} takes no name=value parameters")
        return ("wave", WaveformCard(cls, tuple(positional), tuple(named), self._span(keyword)), keyword)

    def instance(self, meta, children):
        name, *rest = children
        rest = [str(child) if isinstance(child, Token) else child for child in rest]  # "opamp" is a word here
        params = rest.pop() if rest and isinstance(rest[-1], tuple) else ()
        if len(rest) < 2:
            self._fail(name, "expected the pins and then the subcircuit name", "write Xname node1 node2 ... subckt")
        return self._element(KIND_NAMED["subckt"], name, rest[:-1], [("subckt", rest[-1]), ("params", params)])

    # ---- directives ------------------------------------------------------
    def title(self, meta, children):
        return TitleCard(str(children[1]) if len(children) > 1 else "", self.card.span)

    def param(self, meta, children):
        return ParamCard(tuple(children[1:]), self.card.span)

    def subckt(self, meta, children):
        _, name, *rest = children
        params = rest.pop() if rest and isinstance(rest[-1], tuple) else ()
        return SubcktCard(name, tuple(rest), params, self.card.span)

    def ends(self, meta, children):
        return EndsCard(children[1] if len(children) > 1 else None, self.card.span)

    def include(self, meta, children):
        return IncludeCard(children[1], self.card.span)

    def lib(self, meta, children):
        return LibCard(children[1], children[2] if len(children) > 2 else None, self.card.span)

    def endl(self, meta, children):
        return EndlCard(children[1] if len(children) > 1 else None, self.card.span)

    def ic_item(self, meta, children):
        kind, node, token = children
        if str(kind).lower() != "v":
            self._fail(kind, f"expected v(node)=value, not {str(kind)}(...)")
        return (node, self._value(token, "voltage"), self._span(kind))

    def ic(self, meta, children):
        return IcCard(tuple(children[1:]), self.card.span)

    def tran(self, meta, children):
        _, *values = children
        uic = bool(values) and values[-1].type == "UIC"
        if uic:
            values.pop()
        return TranCard(tuple(self._value(v, "time") for v in values), uic, self.card.span)

    def ac(self, meta, children):
        _, variation, points, fstart, fstop = children
        if str(variation).lower() not in AC_SWEEPS:
            self._fail(variation, f"unknown sweep type {str(variation)!r}", "write dec, oct or lin")
        return AcCard(str(variation).lower(), self._value(points, None), self._value(fstart, "frequency"),
                      self._value(fstop, "frequency"), self.card.span)  # fmt: skip

    def dc(self, meta, children):
        _, source, start, stop, step, *nested = children
        values = [self._value(v, None) for v in (start, stop, step)]
        second = (str(nested[0]), *(self._value(v, None) for v in nested[1:])) if nested else None
        return DcCard(str(source), *values, second, self.card.span)

    def op(self, meta, children):
        return OpCard(self.card.span)

    def signal(self, meta, children):
        kind, *nodes = children
        return (str(kind).lower(), nodes[0], nodes[1] if len(nodes) > 1 else None, self._span(kind))

    def word(self, meta, children):
        return ("word", str(children[0]), None, self._span(children[0]))

    def outputs(self, meta, children):
        kept = []
        for kind, a, b, span in children[1:]:
            if kind in _OUTPUT_KINDS and not (kind[0] == "i" and b is not None):
                kept.append((kind, a, b, span))
            elif kind == "word" and a.lower() in ANALYSIS_WORDS:
                continue
            else:
                shown = a if kind == "word" else f"{kind}({a}{',' + b if b else ''})"
                self.diagnostics.append(
                    warning(span, f"{self.head}: {shown} ignored: netc outputs are v(...) and i(...)")
                )
        return OutputsCard(tuple(kept), self.card.span)

    def option(self, meta, children):
        key = str(children[0]).lower()
        if key not in KNOWN_OPTIONS:
            self.diagnostics.append(warning(self._span(children[0]), f"{self.head}: unknown option {key!r} ignored"))
        if len(children) == 1:
            return (key, True, self._span(children[0]))
        token = children[1]
        value = str(token) if token.type == "NAME" else self._value(token, None)
        return (key, value, self._span(children[0]))

    def options(self, meta, children):
        return OptionsCard(tuple(children[1:]), self.card.span)

    def temp(self, meta, children):
        return TempCard(tuple(self._value(v, None) for v in children[1:]), self.card.span)

    def global_nodes(self, meta, children):
        return GlobalCard(tuple(children[1:]), self.card.span)

    def start(self, meta, children):
        return children[0]
