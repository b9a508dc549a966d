"""The Transformer methods of the non-linear cards: D, Q, M, J, behavioural sources, POLY, ``.model``, ``.nodeset``.

`NonlinearCards` is the base of `netc.netlist.transformer.CardTransformer`
(it uses that class's ``card``, ``head``, ``diagnostics`` and value readers).
A device card keeps the words after its fixed nodes as they were written
(``positional``: the model, Q's substrate node, an area), since which word is
the model depends on the models a subcircuit sees; `netc.netlist.devices`
reads them when the hierarchy is flattened, as ngspice does. Behavioural
expressions keep their ``v()``/``i()`` probes until then too.
"""

from __future__ import annotations

from lark import Token, Transformer, v_args

from .diagnostics import NetlistError, warning
from .expressions import parse_expression
from .kinds import KIND_NAMED, KINDS
from .records import ModelCard, NodesetCard, Positional

__all__ = ["NonlinearCards", "MODEL_TYPES"]

#: every ``.model`` type netc reads, upper case -> the kind whose cards use it
MODEL_TYPES = {model: kind.name for kind in KINDS for model in kind.models} | {"R": "resistor"}
#: ngspice's other model types, which netc refuses by name
_OTHER_MODELS = {
    "C": "capacitor", "L": "inductor", "SW": "voltage-controlled switch",
    "CSW": "current-controlled switch", "URC": "uniform RC line", "LTRA": "lossy transmission line",
    "TRANSLINE": "transmission line", "NMF": "MESFET", "PMF": "MESFET", "VDMOS": "power MOSFET (VDMOS)",
}  # fmt: skip


def _expression_text(token: Token) -> tuple[str, int]:
    """A behavioural source's expression without its braces or quotes, and where it starts in the card."""
    text, start = str(token).rstrip(), token.start_pos
    if len(text) >= 2 and (text[0], text[-1]) in (("{", "}"), ("'", "'"), ('"', '"')):
        return text[1:-1], start + 1
    return text, start


@v_args(meta=True)
class NonlinearCards(Transformer):
    """Transformer methods for the non-linear cards (the base of ``CardTransformer``)."""

    # ---- devices -----------------------------------------------------------
    def device_word(self, meta, children):
        token = children[0]
        value = None
        if token.type in ("VALUE", "BRACED", "QUOTED"):
            value = self._value(token, "ratio")
        return Positional((str(token), value, self._span(token)))

    def device_param(self, meta, children):
        name, *values = children
        return ("param", name, values)

    def _device(self, kind_name: str, children):
        kind = KIND_NAMED[kind_name]
        name, *rest = children
        nodes = [item for item in rest if isinstance(item, str) and not isinstance(item, Positional)]
        items = [item for item in rest if not isinstance(item, str) or isinstance(item, Positional)]
        words = [item for item in items if isinstance(item, Positional)]
        params = [item for item in items if not isinstance(item, Positional)]
        off = [word for word in words if word[0].lower() == "off"]
        if off and words.index(off[0]) == 0:
            self._fail_at(off[0][2], f"expected the model name before OFF, got {off[0][0]!r}")
        words = [word for word in words if word[0].lower() != "off"]
        if not words:
            self._fail(name, f"expected a model name after the {len(nodes)} nodes", f"write {kind.card}")
        fields: list[tuple[str, object]] = [("positional", tuple(words))]
        if off:
            fields.append(("off", True))
        for _, key, values in params:
            fields.extend(self._device_param(kind, key, values))
        return self._element(kind, name, nodes, fields)

    def _device_param(self, kind, key: Token, values: list[Token]):
        param = next((p for p in kind.params if p.name == str(key).lower()), None)
        if param is None or param.name == "off":
            self._fail(key, f"parameter {str(key)!r} is not supported", _takes(kind))
        if param.ignored:
            self.diagnostics.append(warning(self._span(key), f"{self.head}: {param.ignored}; ignored"))
            return []
        least, most = param.count
        if not least <= len(values) <= most:
            wanted = f"{most} value" + ("s" if most > 1 else "") if least == most else f"{least} to {most} values"
            self._fail(key, f"{param.name}= takes {wanted}, not {len(values)}")
        read = [self._value(token, param.quantity) for token in values]
        return [(param.attribute, tuple(read) if most > 1 else read[0])]

    def diode(self, meta, children):
        return self._device("diode", children)

    def bjt(self, meta, children):
        return self._device("bjt", children)

    def mosfet(self, meta, children):
        return self._device("mosfet", children)

    def jfet(self, meta, children):
        return self._device("jfet", children)

    # ---- behavioural sources -------------------------------------------------
    def _behavioural(self, kind_name: str, children):
        name, n1, n2, _, text = children
        body, start = _expression_text(text)
        expression = parse_expression(body, lambda k: self.card.span_at(start + k), limits=self.limits,
                                      what=f"{self.head}: ")  # fmt: skip
        self.diagnostics.extend(expression.warnings)
        return self._element(KIND_NAMED[kind_name], name, (n1, n2), [("expression", expression)])

    def bvoltage(self, meta, children):
        return self._behavioural("bvoltage", children)

    def bcurrent(self, meta, children):
        return self._behavioural("bcurrent", children)

    def poly_arg(self, meta, children):
        return children[0]

    def poly(self, meta, children):
        """``E/G n+ n- POLY(n) nc1+ nc1- ... p0 p1 ...``, ``F/H n+ n- POLY(n) V1 ... p0 p1 ...``."""
        name, n1, n2, keyword, count, *args = children
        letter = self.head[0].upper()
        dimension = self._value(count, None)
        if dimension != int(dimension) or not 1 <= dimension <= 20:
            self._fail(count, f"POLY({count}) needs a whole number of controls from 1 to 20")
        dimension = int(dimension)
        per, what = (2, "control nodes") if letter in "EG" else (1, "controlling voltage sources")
        words = [str(arg) for arg in args]
        if len(words) <= per * dimension:
            self._fail(keyword, f"POLY({dimension}) needs {per * dimension} {what} and then at least one coefficient")
        controls = tuple(words[: per * dimension])
        coefficients = tuple(self._value(token, None) for token in args[per * dimension :])
        kind = "bvoltage" if letter in "EH" else "bcurrent"
        source = "v" if letter in "EG" else "i"
        return self._element(KIND_NAMED[kind], name, (n1, n2), [("poly", (source, controls, coefficients))])

    # ---- directives ------------------------------------------------------------
    def model_param(self, meta, children):
        key, token = children
        if token.type == "VALUE":
            from .values import read_number

            value = self._value(token, None) if read_number(str(token)) is not None else str(token)
        elif token.type == "NAME":
            value = str(token)  # a parameter's name, or a vendor's word (mfg=NXP): decided when flattened
        else:
            value = self._value(token, None)
        return (str(key), value, self._span(key))

    def model(self, meta, children):
        _, name, model_type, *params = children
        upper = model_type.upper()
        if upper not in MODEL_TYPES:
            what = _OTHER_MODELS.get(upper)
            known = ", ".join(MODEL_TYPES)
            message = (f".model {name}: {what} models ({upper}) are not supported" if what
                       else f".model {name}: unknown model type {model_type!r}")  # fmt: skip
            raise NetlistError.at(self.card.span, message, f"netc reads {known} models")
        return ModelCard(name, upper, tuple(p for p in params if isinstance(p, tuple)), self.card.span)

    def nodeset(self, meta, children):
        return NodesetCard(tuple(children[1:]), self.card.span)

    def _fail_at(self, span, message: str, hint: str | None = None):
        raise NetlistError.at(span, f"{self.head}: {message}", hint)


def _takes(kind) -> str:
    named = [p.name for p in kind.params if p.name != "off"]
    return f"{kind.letter} cards take " + ", ".join(f"{name.upper()}=" for name in named) + " and OFF"
