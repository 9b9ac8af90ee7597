"""The rule-condition language: parsed, typed against the field registry, compiled from the tree.

Grammar (lowest precedence first)::

    expr    := and ("or" and)*
    and     := not ("and" not)*
    not     := "not" not | compare
    compare := sum (("<" | "<=" | ">" | ">=" | "==" | "!=") sum)?
             | sum ["not"] "in" "[" literal ("," literal)* "]"
    sum     := product (("+" | "-") product)*
    product := unary (("*" | "/") unary)*
    unary   := "-" unary | atom
    atom    := NUMBER | "true" | "false" | STRING | FIELD | "(" expr ")"
             | FUNC "(" sum ("," sum)* ")"

``FIELD`` is a name from :data:`asildrive.knowledge.fields.FIELDS`; ``FUNC`` is ``abs``, ``min``
or ``max``; a ``STRING`` ('red') may only be compared with an Enum field and must be one of its
values. There is no attribute access, indexing, or call of anything else. The text is never
eval'd: the typed tree is compiled to Python source made only of slot numbers, a fixed operator
table and names of constants (see :func:`compile_rule_base`).

Evaluation is three-valued (Kleene): a NaN or missing fact is *unknown* (``None``), which
propagates through arithmetic and comparisons; ``unknown and false`` is false, ``unknown or
true`` is true, ``not unknown`` is unknown. The rule engine decides what an unknown result means
(a stop rule fires on it).
"""

from __future__ import annotations

import dataclasses
import difflib
import enum
import re
from collections.abc import Callable, Sequence
from typing import Any

from asildrive.errors import UserError
from asildrive.knowledge.fields import BOOL, ENUM, FIELDS, NUMBER, Field, valid_choices

Getter = Callable[[Sequence[Any]], Any]

_TOKEN = re.compile(
    r"\s*(?:(?P<num>\d+\.\d*|\.\d+|\d+)|(?P<name>[A-Za-z_][A-Za-z0-9_]*)"
    r"|(?P<str>'[^']*'|\"[^\"]*\")|(?P<op><=|>=|==|!=|[<>()\[\],+\-*/]))"
)
_KEYWORDS = {"and", "or", "not", "in", "true", "false"}
_FUNCS = {"abs": 1, "min": 2, "max": 2}
_COMPARE = {"<", "<=", ">", ">=", "==", "!="}


class ConditionError(UserError):
    """A condition that cannot be parsed or typed; ``column`` is 1-based."""

    def __init__(self, message: str, column: int) -> None:
        super().__init__(f"column {column}: {message}")
        self.column = column


@dataclasses.dataclass(frozen=True, slots=True)
class Token:
    kind: str  # num, name, str, op, end
    text: str
    column: int


def tokenize(text: str) -> list[Token]:
    tokens: list[Token] = []
    pos = 0
    while pos < len(text):
        if text[pos:].strip() == "":
            break
        match = _TOKEN.match(text, pos)
        if match is None or match.end() == pos:
            bad = len(text[pos:]) - len(text[pos:].lstrip()) + pos
            if text[bad] == ".":
                raise ConditionError(
                    "'.' (attribute access) is not allowed in a condition", bad + 1
                )
            raise ConditionError(f"unexpected character {text[bad]!r}", bad + 1)
        kind = match.lastgroup or "op"
        tokens.append(Token(kind, match.group(kind), match.start(kind) + 1))
        pos = match.end()
    tokens.append(Token("end", "", len(text) + 1))
    return tokens


@dataclasses.dataclass(frozen=True, slots=True)
class Node:
    """A typed tree node: ``op`` with children, or a leaf value."""

    op: str  # num, bool, enum, field, neg, + - * /, call:NAME, compare ops, in, and, or, not
    kind: str  # NUMBER, BOOL or ENUM (the node's type)
    children: tuple[Node, ...] = ()
    value: Any = None  # literal value, Field, or tuple of Enum members for "in"
    enum: type[enum.Enum] | None = None

    def canonical(self) -> str:
        """A normal form for duplicate detection (commutative and/or sorted)."""
        if not self.children:
            leaf = self.value.name if isinstance(self.value, Field) else self.value
            return f"{self.op}:{leaf!r}"
        parts = [c.canonical() for c in self.children]
        if self.op in ("and", "or"):
            parts.sort()
        return f"({self.op} {' '.join(parts)}{'' if self.value is None else repr(self.value)})"

    def fields(self) -> set[str]:
        """Names of the registry fields this tree reads."""
        names = {self.value.name} if isinstance(self.value, Field) else set()
        for child in self.children:
            names |= child.fields()
        return names


class _Parser:
    def __init__(self, text: str) -> None:
        self.tokens = tokenize(text)
        self.pos = 0

    # token helpers
    def peek(self) -> Token:
        return self.tokens[self.pos]

    def take(self) -> Token:
        token = self.tokens[self.pos]
        if token.kind != "end":  # never move past the end
            self.pos += 1
        return token

    def accept(self, text: str) -> bool:
        token = self.peek()
        if token.kind in ("op", "name") and token.text == text:
            self.pos += 1
            return True
        return False

    def expect(self, text: str) -> None:
        if not self.accept(text):
            token = self.peek()
            found = token.text or "end of condition"
            raise ConditionError(f"expected {text!r}, found {found!r}", token.column)

    # grammar
    def parse(self) -> Node:
        node = self.parse_or()
        token = self.peek()
        if token.kind != "end":
            raise ConditionError(f"unexpected {token.text!r}", token.column)
        _require(node, BOOL, "a condition must be true/false", 1)
        return node

    def parse_or(self) -> Node:
        return self._chain("or", self.parse_and)

    def parse_and(self) -> Node:
        return self._chain("and", self.parse_not)

    def _chain(self, word: str, operand: Callable[[], Node]) -> Node:
        column = self.peek().column
        nodes = [operand()]
        while self.accept(word):
            nodes.append(operand())
        if len(nodes) == 1:
            return nodes[0]
        for node in nodes:
            _require(node, BOOL, f"'{word}' needs true/false operands", column)
        return Node(word, BOOL, tuple(nodes))

    def parse_not(self) -> Node:
        column = self.peek().column
        if self.accept("not"):
            operand = self.parse_not()
            _require(operand, BOOL, "'not' needs a true/false operand", column)
            return Node("not", BOOL, (operand,))
        return self.parse_compare()

    def parse_compare(self) -> Node:
        left = self.parse_sum()
        token = self.peek()
        if token.kind == "op" and token.text in _COMPARE:
            self.take()
            right = self.parse_sum()
            return _typed_compare(token.text, left, right, token.column)
        if token.kind == "name" and token.text in ("in", "not"):
            return self.parse_in(left)
        return left

    def parse_in(self, left: Node) -> Node:
        column = self.peek().column
        negate = self.accept("not")
        self.expect("in")
        self.expect("[")
        literals = [self.take()]
        while self.accept(","):
            literals.append(self.take())
        self.expect("]")
        if left.kind != ENUM or left.enum is None:
            raise ConditionError("'in' needs an Enum field on its left", column)
        members = tuple(_enum_member(left.enum, t, left) for t in literals)
        node = Node("in", BOOL, (left,), members)
        return Node("not", BOOL, (node,)) if negate else node

    def parse_sum(self) -> Node:
        node = self.parse_product()
        while self.peek().kind == "op" and self.peek().text in "+-":
            token = self.take()
            node = _arith(token.text, node, self.parse_product(), token.column)
        return node

    def parse_product(self) -> Node:
        node = self.parse_unary()
        while self.peek().kind == "op" and self.peek().text in "*/":
            token = self.take()
            node = _arith(token.text, node, self.parse_unary(), token.column)
        return node

    def parse_unary(self) -> Node:
        token = self.peek()
        if token.kind == "op" and token.text == "-":
            self.take()
            operand = self.parse_unary()
            _require(operand, NUMBER, "'-' needs a number", token.column)
            return Node("neg", NUMBER, (operand,))
        return self.parse_atom()

    def parse_atom(self) -> Node:
        token = self.take()
        if token.kind == "num":
            return Node("num", NUMBER, value=float(token.text))
        if token.kind == "str":
            return Node("str", "str", value=token.text[1:-1])
        if token.kind == "op" and token.text == "(":
            node = self.parse_or()
            self.expect(")")
            return node
        if token.kind == "name":
            return self.parse_name(token)
        found = token.text or "end of condition"
        raise ConditionError(f"expected a value, found {found!r}", token.column)

    def parse_name(self, token: Token) -> Node:
        name = token.text
        if name in ("true", "false"):
            return Node("bool", BOOL, value=name == "true")
        if self.peek().text == "(":
            return self.parse_call(token)
        if name in _KEYWORDS:
            raise ConditionError(f"expected a value, found {name!r}", token.column)
        field = FIELDS.get(name)
        if field is None:
            raise ConditionError(f"unknown field {name!r}{_suggest(name, FIELDS)}", token.column)
        return Node("field", field.kind, value=field, enum=field.enum)

    def parse_call(self, token: Token) -> Node:
        arity = _FUNCS.get(token.text)
        if arity is None:
            allowed = ", ".join(sorted(_FUNCS))
            raise ConditionError(
                f"unknown function {token.text!r} (allowed: {allowed})", token.column
            )
        self.expect("(")
        args = [self.parse_sum()]
        while self.accept(","):
            args.append(self.parse_sum())
        self.expect(")")
        if len(args) != arity:
            raise ConditionError(f"{token.text}() takes {arity} argument(s)", token.column)
        for arg in args:
            _require(arg, NUMBER, f"{token.text}() needs numbers", token.column)
        return Node(f"call:{token.text}", NUMBER, tuple(args))


def _suggest(name: str, choices: Any) -> str:
    close = difflib.get_close_matches(name, list(choices), n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _require(node: Node, kind: str, message: str, column: int) -> None:
    if node.kind != kind:
        raise ConditionError(message, column)


def _arith(op: str, left: Node, right: Node, column: int) -> Node:
    _require(left, NUMBER, f"{op!r} needs numbers", column)
    _require(right, NUMBER, f"{op!r} needs numbers", column)
    return Node(op, NUMBER, (left, right))


def _enum_member(cls: type[enum.Enum], token: Token, field_node: Node) -> enum.Enum:
    if token.kind != "str":
        raise ConditionError(f"expected a quoted value, found {token.text!r}", token.column)
    text = token.text[1:-1]
    for member in cls:
        if member.value == text:
            return member
    field = field_node.value
    choices = ", ".join(valid_choices(field)) if isinstance(field, Field) else ""
    raise ConditionError(f"{text!r} is not a value of {cls.__name__} ({choices})", token.column)


def _typed_compare(op: str, left: Node, right: Node, column: int) -> Node:
    if left.kind == ENUM and right.op == "str":
        right = _enum_leaf(left, right, column)
    elif right.kind == ENUM and left.op == "str":
        left = _enum_leaf(right, left, column)
    if left.kind != right.kind or left.kind == "str":
        raise ConditionError(f"cannot compare {left.kind} with {right.kind}", column)
    if left.kind != NUMBER and op not in ("==", "!="):
        raise ConditionError(f"{op!r} needs numbers; use == or != here", column)
    if left.kind == ENUM and left.enum is not right.enum:
        raise ConditionError("cannot compare values of different Enum fields", column)
    return Node(op, BOOL, (left, right))


def _enum_leaf(field_node: Node, literal: Node, column: int) -> Node:
    assert field_node.enum is not None
    token = Token("str", f"'{literal.value}'", column)
    member = _enum_member(field_node.enum, token, field_node)
    return Node("enum", ENUM, value=member, enum=field_node.enum)


def parse_condition(text: str) -> Node:
    """Parse and type-check a condition; raises :class:`ConditionError`."""
    if not isinstance(text, str) or not text.strip():
        raise ConditionError("empty condition", 1)
    return _Parser(text).parse()


# ---------------------------------------------------------------------------------------------
# compilation: the typed tree becomes the source of one Python function over a facts vector
# (index per field, None = unknown). The source is built only from the tree: slot numbers, the
# fixed operator table below and names of constants bound in the function's namespace; no text
# of the condition reaches it. One function per rule base evaluates every rule in one call.

_ARITHMETIC = {"+", "-", "*", "/"}


class _Source:
    """Builds Kleene-logic Python expressions for typed nodes."""

    def __init__(self, index: dict[str, int]) -> None:
        self.index = index
        self.constants: dict[str, Any] = {}
        self._temps = 0

    def temp(self) -> str:
        self._temps += 1
        return f"_t{self._temps}"

    def constant(self, value: Any) -> str:
        name = f"_k{len(self.constants)}"
        self.constants[name] = value
        return name

    def expr(self, node: Node) -> str:
        op = node.op
        if op in ("num", "bool", "enum"):
            return self.constant(node.value)
        if op == "field":
            return f"_f[{self.index[node.value.name]}]"
        if op in ("neg", "not", "in"):
            return self._unary(node)
        if op.startswith("call:"):
            return self._checked(node.children, f"{op[5:]}({{}})", ", ")
        if op in ("and", "or"):
            return self._junction(node)
        if op in _ARITHMETIC:
            return self._arith(node)
        if op in _COMPARE:
            return self._checked(node.children, f"{{}} {op} {{}}")
        raise ConditionError(f"cannot compile {op!r}", 1)

    def _unary(self, node: Node) -> str:
        t = self.temp()
        inner = self.expr(node.children[0])
        body = {"neg": f"-{t}", "not": f"not {t}"}.get(node.op)
        if body is None:  # in
            body = f"{t} in {self.constant(frozenset(node.value))}"
        return f"(None if ({t} := {inner}) is None else {body})"

    def _checked(self, children: tuple[Node, ...], template: str, sep: str = "") -> str:
        """None when any operand is unknown (operands are evaluated left to right, stopping at
        the first unknown), else ``template`` over the operands."""
        temps = [self.temp() for _ in children]
        tests = " or ".join(
            f"({t} := {self.expr(c)}) is None" for t, c in zip(temps, children, strict=True)
        )
        body = template.format(sep.join(temps)) if sep else template.format(*temps)
        return f"(None if {tests} else {body})"

    def _arith(self, node: Node) -> str:
        """Like a comparison, and a NaN result (inf - inf) or a division by zero is unknown."""
        a, b, r = self.temp(), self.temp(), self.temp()
        left, right = (self.expr(c) for c in node.children)
        zero = f" or {b} == 0" if node.op == "/" else ""
        return (
            f"(None if ({a} := {left}) is None or ({b} := {right}) is None{zero}"
            f" or ({r} := {a} {node.op} {b}) != {r} else {r})"
        )

    def _junction(self, node: Node) -> str:
        """Kleene and / or: the deciding value at the first child that has it, else unknown if
        any child was unknown."""
        decide, other = ("False", "True") if node.op == "and" else ("True", "False")
        temps = [self.temp() for _ in node.children]
        tests = " or ".join(
            f"({t} := {self.expr(c)}) is {decide}"
            for t, c in zip(temps, node.children, strict=True)
        )
        unknown = " or ".join(f"{t} is None" for t in temps)
        return f"({decide} if {tests} else (None if {unknown} else {other}))"


def _define(source: str, constants: dict[str, Any], name: str) -> Callable[..., Any]:
    namespace = {"__builtins__": {"abs": abs, "min": min, "max": max}, **constants}
    exec(compile(source, f"<compiled {name}>", "exec"), namespace)  # built from the typed tree only
    return namespace[name]


def compile_node(node: Node, index: dict[str, int]) -> Getter:
    """A callable ``f(facts) -> value | None`` for ``node``; ``index`` maps field -> slot."""
    src = _Source(index)
    body = src.expr(node)
    return _define(f"def condition(_f):\n    return {body}\n", src.constants, "condition")


def compile_rule_base(
    nodes: Sequence[Node], fires_on_unknown: Sequence[bool], index: dict[str, int]
) -> Callable[[Sequence[Any]], list[tuple[int, bool]]]:
    """One callable over a facts vector that evaluates every condition in order and returns
    ``(position, unknown)`` for each that fires: true, or unknown where ``fires_on_unknown``."""
    src = _Source(index)
    lines = ["def rule_base(_f):", "    fired = []"]
    for i, (node, on_unknown) in enumerate(zip(nodes, fires_on_unknown, strict=True)):
        lines.append(f"    v = {src.expr(node)}")
        test = "v is not False" if on_unknown else "v is True"
        lines.append(f"    if {test}:\n        fired.append(({i}, v is None))")
    lines.append("    return fired\n")
    return _define("\n".join(lines), src.constants, "rule_base")
