"""``@frozen`` behaves as ``dataclass(frozen=True, slots=True)``, with its own __init__."""

from __future__ import annotations

import dataclasses

import pytest

from asildrive.frozen import frozen


@frozen
class Point:
    x: float
    y: float = 2.0
    tags: tuple[str, ...] = dataclasses.field(default_factory=tuple)
    notes: list[str] = dataclasses.field(default_factory=list)


@dataclasses.dataclass(frozen=True, slots=True)
class Reference:
    x: float
    y: float = 2.0
    tags: tuple[str, ...] = dataclasses.field(default_factory=tuple)
    notes: list[str] = dataclasses.field(default_factory=list)


def test_same_values_defaults_and_factories_as_the_generated_init() -> None:
    for args, kwargs in (((1.0,), {}), ((1.0, 3.0), {"tags": ("a",)}), ((), {"x": 0.5})):
        ours, ref = Point(*args, **kwargs), Reference(*args, **kwargs)
        assert dataclasses.astuple(ours) == dataclasses.astuple(ref)
    assert Point(1.0).notes is not Point(1.0).notes  # a fresh list per instance


def test_frozen_eq_hash_replace_and_the_signature_errors() -> None:
    p = Point(1.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        p.x = 2.0  # type: ignore[misc]
    assert p == Point(1.0) and p != Point(1.5)
    assert hash(Point(1.0, tags=("a",), notes=None)) == hash(Point(1.0, tags=("a",), notes=None))
    assert dataclasses.replace(p, y=5.0) == Point(1.0, 5.0)
    with pytest.raises(TypeError):
        Point()  # type: ignore[call-arg]
    with pytest.raises(TypeError):
        Point(1.0, z=3)  # type: ignore[call-arg]
    assert not hasattr(p, "__dict__")  # slotted


def test_post_init_classes_keep_the_generated_init() -> None:
    @frozen
    class Checked:
        x: float

        def __post_init__(self) -> None:
            if self.x < 0:
                raise ValueError("negative")

    with pytest.raises(ValueError):
        Checked(-1.0)
    assert Checked(1.0).x == 1.0


def test_labels_keep_enum_behaviour() -> None:
    import orjson

    from asildrive.frozen import Label

    class Light(Label):
        RED = "red"
        GREEN = "green"

    assert Light("red") is Light.RED and Light["GREEN"] is Light.GREEN
    assert Light.RED.value == "red" and Light.RED.name == "RED"
    assert {Light.RED: 1}[Light.RED] == 1 and Light.RED != "red"
    assert orjson.dumps([Light.RED, Light.GREEN]) == b'["red","green"]'
    assert list(Light) == [Light.RED, Light.GREEN]
