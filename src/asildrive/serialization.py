"""Messages from plain data (JSON / YAML mappings), checked field by field.

:func:`from_data` is the inverse of :func:`asildrive.messages.to_jsonable`: Enums by value,
nested dataclasses from mappings, tuples from lists, and ``"nan"`` / ``"inf"`` strings back to
floats. Unknown keys and bad values raise :class:`DataError` naming the path and the choices.
"""

from __future__ import annotations

import dataclasses
import enum
import functools
import types
import typing
from collections.abc import Mapping
from typing import Any

import asildrive.messages as messages
from asildrive.errors import UserError

_FLOAT_WORDS = {"nan": float("nan"), "inf": float("inf"), "-inf": float("-inf")}


class DataError(UserError):
    """Plain data that does not describe a message; the text names the path."""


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
        raise DataError(f"{path}: expected a number, got {_short(value)}")
    try:
        return float(value)
    except OverflowError:  # an integer of hundreds of digits
        raise DataError(f"{path}: number too large ({len(str(value))} digits)") from None


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else f"{text[:57]}..."


def _scalar(tp: type, value: Any, path: str) -> Any:
    if tp is int and isinstance(value, int) and not isinstance(value, bool):
        return value
    if tp is not int and isinstance(value, tp):
        return value
    raise DataError(f"{path}: expected {tp.__name__}, got {value!r}")
