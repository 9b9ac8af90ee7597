"""The rule-condition language: parsed here, typed against the field registry, never eval'd.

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
values. There is no attribute access, indexing, or call of anything else.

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

from asildrive.knowledge.fields import BOOL, ENUM, FIELDS, NUMBER, Field, valid_choices

Getter = Callable[[Sequence[Any]], Any]

_TOKEN = re.compile(
    r"\s*(?:(?P<num>\d+\.\d*|\.\d+|\d+)|(?P<name>[A-Za-z_][A-Za-z0-9_]*)"
    r"|(?P<str>'[^']*'|\"[^\"]*\")|(?P<op><=|>=|==|!=|[<>()\[\],+\-*/]))"
)
_KEYWORDS = {"and", "or", "not", "in", "true", "false"}
_FUNCS = {"abs": 1, "min": 2, "max": 2}
_COMPARE = {"<", "<=", ">", ">=", "==", "!="}


class ConditionError(ValueError):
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
# compilation to plain closures over a facts vector (index per field, None = unknown)


def compile_node(node: Node, index: dict[str, int]) -> Getter:
    """A callable ``f(facts) -> value | None`` for ``node``; ``index`` maps field -> slot."""
    builder = _BUILDERS.get(node.op) or _BUILDERS[node.op.split(":")[0]]
    return builder(node, index)


def _leaf(node: Node, _index: dict[str, int]) -> Getter:
    value = node.value
    return lambda _facts: value


def _field(node: Node, index: dict[str, int]) -> Getter:
    slot = index[node.value.name]
    return lambda facts: facts[slot]


def _neg(node: Node, index: dict[str, int]) -> Getter:
    f = compile_node(node.children[0], index)

    def neg(facts: Sequence[Any]) -> Any:
        v = f(facts)
        return None if v is None else -v

    return neg


_ARITH = {
    "+": lambda a, b: a + b,
    "-": lambda a, b: a - b,
    "*": lambda a, b: a * b,
    "/": lambda a, b: a / b if b != 0 else None,
    "<": lambda a, b: a < b,
    "<=": lambda a, b: a <= b,
    ">": lambda a, b: a > b,
    ">=": lambda a, b: a >= b,
    "==": lambda a, b: a == b,
    "!=": lambda a, b: a != b,
}


def _compare(node: Node, index: dict[str, int]) -> Getter:
    f, g = (compile_node(c, index) for c in node.children)
    op = _ARITH[node.op]

    def compare(facts: Sequence[Any]) -> Any:
        a = f(facts)
        if a is None:
            return None
        b = g(facts)
        return None if b is None else op(a, b)

    return compare


def _binary(node: Node, index: dict[str, int]) -> Getter:
    f, g = (compile_node(c, index) for c in node.children)
    op = _ARITH[node.op]

    def binary(facts: Sequence[Any]) -> Any:
        a = f(facts)
        if a is None:
            return None
        b = g(facts)
        if b is None:
            return None
        result = op(a, b)
        return None if result != result else result  # inf - inf and the like: unknown

    return binary


def _call(node: Node, index: dict[str, int]) -> Getter:
    fs = [compile_node(c, index) for c in node.children]
    func = {"abs": abs, "min": min, "max": max}[node.op.split(":")[1]]

    def call(facts: Sequence[Any]) -> Any:
        args = [f(facts) for f in fs]
        return None if None in args else func(*args)

    return call


def _in(node: Node, index: dict[str, int]) -> Getter:
    f = compile_node(node.children[0], index)
    members = frozenset(node.value)

    def is_in(facts: Sequence[Any]) -> Any:
        v = f(facts)
        return None if v is None else v in members

    return is_in


def _not(node: Node, index: dict[str, int]) -> Getter:
    f = compile_node(node.children[0], index)

    def negate(facts: Sequence[Any]) -> Any:
        v = f(facts)
        return None if v is None else not v

    return negate


def _and(node: Node, index: dict[str, int]) -> Getter:
    fs = tuple(compile_node(c, index) for c in node.children)

    def conj(facts: Sequence[Any]) -> Any:
        unknown = False
        for f in fs:
            v = f(facts)
            if v is False:
                return False
            if v is None:
                unknown = True
        return None if unknown else True

    return conj


def _or(node: Node, index: dict[str, int]) -> Getter:
    fs = tuple(compile_node(c, index) for c in node.children)

    def disj(facts: Sequence[Any]) -> Any:
        unknown = False
        for f in fs:
            v = f(facts)
            if v is True:
                return True
            if v is None:
                unknown = True
        return None if unknown else False

    return disj


_BUILDERS: dict[str, Callable[[Node, dict[str, int]], Getter]] = {
    "num": _leaf,
    "bool": _leaf,
    "enum": _leaf,
    "field": _field,
    "neg": _neg,
    "call": _call,
    "in": _in,
    "not": _not,
    "and": _and,
    "or": _or,
    **{op: _binary for op in "+-*/"},
    **{op: _compare for op in _COMPARE},
}
