"""``@frozen``: an immutable, slotted dataclass whose ``__init__`` is cheap; ``Label``: an Enum
that hashes by identity.

The messages and world records of every tick are frozen dataclasses. The ``__init__`` that
``dataclasses`` writes for a frozen class sets each field through ``object.__setattr__`` (a
global lookup and a call per field), about 1.2 us for ten fields here. This decorator keeps the
class exactly as ``dataclass(frozen=True, slots=True)`` makes it (fields, eq, hash, repr,
``replace``, the FrozenInstanceError on assignment) and swaps in an ``__init__`` with the same
signature that writes each slot through its descriptor, about 0.7 us. Classes with
``__post_init__``, init-only or keyword-only fields keep the generated ``__init__``.
"""

from __future__ import annotations

import dataclasses
import enum
import operator
from typing import Any, TypeVar

T = TypeVar("T")

_MISSING = object()  # a default_factory field that was not given


def frozen(cls: type[T]) -> type[T]:
    """``dataclass(frozen=True, slots=True)`` with a faster ``__init__``."""
    cls = dataclasses.dataclass(frozen=True, slots=True)(cls)
    fields = dataclasses.fields(cls)  # type: ignore[arg-type]
    if hasattr(cls, "__post_init__") or any(not f.init or f.kw_only for f in fields):
        return cls
    cls.__init__ = _init_for(cls, fields)  # type: ignore[misc]
    return cls


def _init_for(cls: type, fields: tuple[dataclasses.Field, ...]) -> Any:
    namespace: dict[str, Any] = {"_MISSING": _MISSING}
    params, body = [], []
    for f in fields:
        name = f.name
        namespace[f"_set_{name}"] = cls.__dict__[name].__set__  # the slot's descriptor
        if f.default is not dataclasses.MISSING:
            namespace[f"_default_{name}"] = f.default
            params.append(f"{name}=_default_{name}")
        elif f.default_factory is not dataclasses.MISSING:
            namespace[f"_factory_{name}"] = f.default_factory
            params.append(f"{name}=_MISSING")
            body.append(f"    if {name} is _MISSING:\n        {name} = _factory_{name}()")
        else:
            params.append(name)
        body.append(f"    _set_{name}(self, {name})")
    source = f"def __init__(self, {', '.join(params)}):\n" + "\n".join(body or ["    pass"])
    exec(source, namespace)  # names and defaults of the class's own fields only
    init = namespace["__init__"]
    init.__qualname__ = f"{cls.__qualname__}.__init__"
    init.__module__ = cls.__module__
    return init


class Label(enum.Enum):
    """An Enum whose members hash by identity and read ``value`` / ``name`` without a Python
    call. Members are singletons compared by identity, so identity hashing keeps the same
    equality. In Python 3.11 ``Enum.__hash__`` and the ``value`` property are Python-level calls,
    made on every dict or set lookup keyed by a member and for every member orjson writes (over
    a hundred a tick in the trace)."""

    __hash__ = object.__hash__
    value = property(operator.attrgetter("_value_"))  # type: ignore[assignment]
    name = property(operator.attrgetter("_name_"))  # type: ignore[assignment]
