"""The world's boundaries, read from the sources with ``ast``: only ``world/sumo/`` touches
SUMO (libsumo, traci, sumolib), only ``world/factory.py`` builds a ``SumoWorld`` or reaches
into ``world.sumo`` for a world, and no class of the world's backend or sensors outgrows
:data:`MAX_CLASS_LINES`."""

from __future__ import annotations

import ast
import functools
from pathlib import Path

import pytest

SRC = Path(__file__).parents[2] / "src" / "asildrive"
SUMO = SRC / "world" / "sumo"
FACTORY = SRC / "world" / "factory.py"
SIMULATOR_MODULES = frozenset({"libsumo", "traci", "sumolib"})
MAX_CLASS_LINES = 250


def _modules() -> list[Path]:
    return sorted(SRC.rglob("*.py"))


@functools.cache
def _tree(path: Path) -> ast.Module:
    return ast.parse(path.read_text(encoding="utf-8"), str(path))


def _imports(tree: ast.Module) -> list[str]:
    """Every imported module name, function-local imports included."""
    names: list[str] = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
            names.append(node.module)
    return names


def _outside_backend() -> list[Path]:
    return [p for p in _modules() if SUMO not in p.parents]


def test_only_the_sumo_backend_imports_sumo() -> None:
    bad = [
        f"{p.relative_to(SRC)}: {name}"
        for p in _outside_backend()
        for name in _imports(_tree(p))
        if name.split(".")[0] in SIMULATOR_MODULES
    ]
    assert not bad, bad


CARLA = SRC / "world" / "carla"


def test_only_the_carla_backend_imports_carla() -> None:
    bad = [
        f"{p.relative_to(SRC)}: {name}"
        for p in _modules()
        if CARLA not in p.parents
        for name in _imports(_tree(p))
        if name.split(".")[0] == "carla" or name.startswith("asildrive.world.carla")
        if p != FACTORY
    ]
    assert not bad, bad


def test_only_the_factory_builds_a_sumo_world() -> None:
    bad = []
    for p in _outside_backend():
        if p == FACTORY:
            continue
        for node in ast.walk(_tree(p)):
            if isinstance(node, ast.Call):
                f = node.func
                name = f.id if isinstance(f, ast.Name) else getattr(f, "attr", "")
                if name == "SumoWorld":
                    bad.append(f"{p.relative_to(SRC)}:{node.lineno}")
    assert not bad, bad


def test_only_the_factory_reaches_into_the_backend() -> None:
    bad = [
        f"{p.relative_to(SRC)}: {name}"
        for p in _outside_backend()
        if p != FACTORY
        for name in _imports(_tree(p))
        if name.startswith("asildrive.world.sumo")
    ]
    assert not bad, bad


def _class_cases() -> list:
    cases = []
    for folder in ("sumo", "sensors", "carla"):
        for path in sorted((SRC / "world" / folder).glob("*.py")):
            cases.append(pytest.param(path, id=f"{folder}/{path.name}"))
    return cases


@pytest.mark.parametrize("path", _class_cases())
def test_no_backend_or_sensor_class_is_over_the_size_cap(path: Path) -> None:
    big = {
        node.name: node.end_lineno - node.lineno + 1
        for node in ast.walk(_tree(path))
        if isinstance(node, ast.ClassDef) and node.end_lineno - node.lineno + 1 > MAX_CLASS_LINES
    }
    assert not big, big


def test_an_unknown_backend_is_a_one_line_world_error() -> None:
    from asildrive.world.base import WorldError
    from asildrive.world.factory import load_map_view, make_world

    with pytest.raises(WorldError, match=r"unknown world backend 'unreal' \(choose from: sumo, c"):
        make_world("unreal")
    with pytest.raises(WorldError, match="unknown world backend"):
        load_map_view({"backend": "unreal"})


def test_the_world_imports_no_layer_above_it() -> None:
    """The world (every backend) needs nothing of control, perception or the agents: the
    vehicle's constants come from ``asildrive.defaults``."""
    above = ("asildrive.control", "asildrive.perception", "asildrive.agents", "asildrive.rl")
    bad = [
        f"{p.relative_to(SRC)}: {name}"
        for p in sorted((SRC / "world").rglob("*.py"))
        for name in _imports(_tree(p))
        if name.startswith(above)
    ]
    assert not bad, bad


def test_hazards_use_only_their_site() -> None:
    """A hazard reads the world through :class:`HazardSite` and nothing else of it."""
    from asildrive.world.sumo.hazards import HazardSite

    allowed = {n for n in vars(HazardSite) if not n.startswith("_")}
    allowed |= set(HazardSite.__annotations__)
    used = set()
    for node in ast.walk(_tree(SUMO / "hazards.py")):
        if (
            isinstance(node, ast.Attribute)
            and isinstance(node.value, ast.Attribute)
            and node.value.attr == "site"
        ):
            used.add(node.attr)
        if isinstance(node, ast.Attribute) and node.attr in {"world", "_world"}:
            used.add(f"<{node.attr}>")
    assert used and used <= allowed, used - allowed
