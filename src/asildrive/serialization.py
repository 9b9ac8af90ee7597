"""Messages from plain data (JSON / YAML mappings), checked field by field.

:func:`from_data` is the inverse of :func:`asildrive.messages.to_jsonable`: Enums by value,
nested dataclasses from mappings, tuples from lists, and ``"nan"`` / ``"inf"`` strings back to
floats. Unknown keys and bad values raise :class:`DataError` naming the path and the choices.

:func:`read_json` and :func:`json_problem` read the JSON artifacts a run leaves (``summary.json``,
``meta.json``, ``campaign.json``, ``jobs.json``, ``benchmark.json``, trace lines): a damaged one
(empty, cut short, not UTF-8, not JSON, the wrong shape) is a :class:`DataError` of one line
naming the file and, where there is one, the line.
"""

from __future__ import annotations

import dataclasses
import enum
import functools
import types
import typing
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import orjson

import asildrive.messages as messages
from asildrive.errors import UserError

_FLOAT_WORDS = {"nan": float("nan"), "inf": float("inf"), "-inf": float("-inf")}


class DataError(UserError):
    """Plain data that does not describe a message; the text names the path."""


def json_problem(raw: bytes) -> tuple[int, str] | None:
    """Why ``raw`` is not one JSON document, as (line in ``raw``, what); None when it is one."""
    try:
        orjson.loads(raw)
    except orjson.JSONDecodeError as caught:
        exc = caught
    else:
        return None
    try:
        raw.decode("utf-8")
    except UnicodeDecodeError as bad:
        return raw.count(b"\n", 0, bad.start) + 1, f"not UTF-8 text (byte {bad.start})"
    if not raw.strip():
        return 1, "empty"
    if exc.pos >= len(raw.rstrip()):
        return exc.lineno, "cut short (the JSON ends unfinished)"
    return exc.lineno, f"not valid JSON ({exc.msg}, column {exc.colno})"


def json_kind(value: Any) -> str:
    """The JSON name of a value's type ('an object', 'a list', ..., 'null')."""
    names = {dict: "an object", list: "a list", str: "a string", bool: "a boolean"}
    if value is None:
        return "null"
    return names.get(type(value), "a number" if isinstance(value, int | float) else "?")


# --- shapes of JSON data: a dict of keys (each with its shape), [item shape], a JSON type's name,
# or a tuple of alternatives (None: null) ------------------------------------------------------

NUMBER, INT, STR, BOOL = "a number", "an integer", "a string", "a boolean"
OBJECT: dict[str, Any] = {}  # any object
LIST: list[Any] = []  # any list


def _is(value: Any, kind: str) -> bool:
    if isinstance(value, bool):
        return kind == BOOL
    if kind == NUMBER:
        return isinstance(value, int | float)
    if kind == INT:
        return isinstance(value, int)
    return kind == STR and isinstance(value, str)


def _want(shape: Any) -> str:
    if isinstance(shape, tuple):
        return " or ".join("null" if s is None else _want(s) for s in shape)
    if isinstance(shape, dict | list):
        return "an object" if isinstance(shape, dict) else "a list"
    return shape


def _named(path: str) -> str:
    return f"{path!r} is " if path else ""


def shape_problem(value: Any, shape: Any, path: str = "") -> str | None:
    """The first place where ``value`` differs from ``shape``: "'decision.stop' is 1, expected a
    boolean", "no 'ego'"; None when it fits."""
    if isinstance(shape, tuple):  # alternatives, None: null
        if value is None and None in shape:
            return None
        options = [s for s in shape if s is not None]
        problems = [shape_problem(value, s, path) for s in options]
        if None in problems:
            return None
        if all(isinstance(s, str) for s in options):  # scalars: name every choice
            return f"{_named(path)}{orjson.dumps(value).decode()[:40]}, expected {_want(shape)}"
        return problems[0]
    if isinstance(shape, dict):
        return _object_problem(value, shape, path)
    if isinstance(shape, list):
        if not isinstance(value, list):
            return f"{_named(path)}{json_kind(value)}, expected a list"
        for i, item in enumerate(value if shape else ()):
            problem = shape_problem(item, shape[0], f"{path}[{i}]")
            if problem:
                return problem
        return None
    if not _is(value, shape):
        return f"{_named(path)}{orjson.dumps(value).decode()[:40]}, expected {_want(shape)}"
    return None


def _object_problem(value: Any, shape: dict[str, Any], path: str) -> str | None:
    if not isinstance(value, dict):
        return f"{_named(path)}{json_kind(value)}, expected an object"
    for key, sub in shape.items():
        where = f"{path}.{key}" if path else key
        if key not in value:
            return f"no {where!r}"
        problem = shape_problem(value[key], sub, where)
        if problem:
            return problem
    return None


def read_text(path: Path, error: type[UserError] | None = None) -> str:
    """The UTF-8 text of a user's file; ``error`` (DataError) naming the file and the line of
    the first byte that is not UTF-8 otherwise (a binary file, a file in another encoding)."""
    error = error or DataError
    try:
        raw = Path(path).read_bytes()
    except OSError as exc:
        raise error(f"cannot read {path}: {exc.strerror or exc}") from None
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as bad:
        line = raw.count(b"\n", 0, bad.start) + 1
        raise error(f"{path}:{line}: not UTF-8 text (byte {bad.start}; a binary file?)") from None


def read_json(
    path: Path,
    what: str,
    *,
    kind: type = dict,
    shape: Any = None,
    error: type[UserError] | None = None,
) -> Any:
    """The JSON document in ``path``: a ``kind`` (an object by default) of ``shape`` (see
    :func:`shape_problem`; None: any).

    A file that cannot be read, is empty, cut short, not UTF-8 or not JSON, or has another shape
    raises ``error`` (:class:`DataError` by default) of one line naming the file and the line:
    ``<path>:<line>: not <what>: <what is wrong>`` (``what`` with its article: "an episode
    summary")."""
    error = error or DataError
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise error(f"cannot read {path}: {exc.strerror or exc}") from None
    problem = json_problem(raw)
    if problem is not None:
        line, why = problem
        if why == "empty":
            raise error(f"{path}: empty file, not {what}")
        raise error(f"{path}:{line}: not {what}: {why}")
    data = orjson.loads(raw)
    if not isinstance(data, kind):
        want = "an object" if kind is dict else json_kind(kind())
        raise error(f"{path}: not {what} ({json_kind(data)}, expected {want})")
    problem = None if shape is None else shape_problem(data, shape, "")
    if problem:
        raise error(f"{path}: not {what} ({problem})")
    return data


@functools.cache
def _hints(cls: type) -> dict[str, Any]:
    return typing.get_type_hints(cls, vars(messages))


def from_data(cls: type, data: Any, path: str = "") -> Any:
    """Build a message of type ``cls`` from plain ``data``."""
    return _convert(cls, data, path or cls.__name__)


def _convert(tp: Any, value: Any, path: str) -> Any:
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        return _union(tp, value, path)
    if origin is tuple:
        return _tuple(tp, value, path)
    if origin in (dict, Mapping) or tp is Any:
        return dict(value) if isinstance(value, Mapping) else value
    if isinstance(tp, type) and issubclass(tp, enum.Enum):
        return _enum(tp, value, path)
    if dataclasses.is_dataclass(tp):
        return _dataclass(tp, value, path)
    if tp is float:
        return _float(value, path)
    if tp in (int, bool, str):
        return _scalar(tp, value, path)
    raise DataError(f"{path}: unsupported type {tp!r}")


def _union(tp: Any, value: Any, path: str) -> Any:
    args = [a for a in typing.get_args(tp) if a is not type(None)]
    if value is None:
        return None
    return _convert(args[0], value, path)


def _tuple(tp: Any, value: Any, path: str) -> tuple:
    if not isinstance(value, (list, tuple)):
        raise DataError(f"{path}: expected a list")
    item = typing.get_args(tp)[0]
    return tuple(_convert(item, v, f"{path}[{i}]") for i, v in enumerate(value))


def _enum(cls: type[enum.Enum], value: Any, path: str) -> enum.Enum:
    for member in cls:
        if member.value == value:
            return member
    choices = ", ".join(str(m.value) for m in cls)
    raise DataError(f"{path}: {value!r} is not a valid {cls.__name__} (choose from: {choices})")


def _dataclass(cls: type, value: Any, path: str) -> Any:
    if not isinstance(value, Mapping):
        raise DataError(f"{path}: expected a mapping of {cls.__name__} fields")
    names = {f.name for f in dataclasses.fields(cls) if f.init}
    unknown = [k for k in value if k not in names]
    if unknown:
        raise DataError(f"{path}: unknown field {unknown[0]!r} (valid: {', '.join(sorted(names))})")
    hints = _hints(cls)
    kwargs = {k: _convert(hints[k], v, f"{path}.{k}") for k, v in value.items()}
    try:
        return cls(**kwargs)
    except TypeError as exc:
        raise DataError(f"{path}: {exc}") from None


def _float(value: Any, path: str) -> float:
    if isinstance(value, str) and value.lower() in _FLOAT_WORDS:
        return _FLOAT_WORDS[value.lower()]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise DataError(f"{path}: expected a number, got {short_repr(value)}")
    try:
        return float(value)
    except OverflowError:  # an integer of hundreds of digits
        raise DataError(f"{path}: number too large ({len(str(value))} digits)") from None


def short_repr(value: Any, limit: int = 60) -> str:
    """``repr(value)``, cut to ``limit`` characters with "..." (a 400-digit number in a
    message)."""
    text = repr(value)
    return text if len(text) <= limit else f"{text[: limit - 3]}..."


def _scalar(tp: type, value: Any, path: str) -> Any:
    if tp is int and isinstance(value, int) and not isinstance(value, bool):
        return value
    if tp is not int and isinstance(value, tp):
        return value
    raise DataError(f"{path}: expected {tp.__name__}, got {value!r}")
