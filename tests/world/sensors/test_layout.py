"""The layout of ``asildrive.world.sensors`` (issue 12): classes of at most 250 lines, and
imports between its modules that flow one way (no cycle)."""

from __future__ import annotations

import ast
from pathlib import Path

from asildrive.world import sensors

PACKAGE = Path(sensors.__file__).parent
PREFIX = "asildrive.world.sensors."
MAX_CLASS_LINES = 250


def _modules() -> dict[str, ast.Module]:
    return {
        p.relative_to(PACKAGE).with_suffix("").as_posix().replace("/", "."): ast.parse(
            p.read_text(encoding="utf-8")
        )
        for p in sorted(PACKAGE.rglob("*.py"))
    }


def _imports(tree: ast.Module) -> set[str]:
    """The package's modules that ``tree`` imports (``from asildrive.world.sensors.x import``)."""
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith(PREFIX):
            out.add(node.module.removeprefix(PREFIX))
        elif isinstance(node, ast.Import):
            out |= {a.name.removeprefix(PREFIX) for a in node.names if a.name.startswith(PREFIX)}
    return out


def test_no_class_is_over_250_lines() -> None:
    long = [
        f"{name}.{node.name}: {node.end_lineno - node.lineno + 1} lines"
        for name, tree in _modules().items()
        for node in ast.walk(tree)
        if isinstance(node, ast.ClassDef) and node.end_lineno - node.lineno + 1 > MAX_CLASS_LINES
    ]
    assert not long, long


def test_imports_inside_the_package_have_no_cycle() -> None:
    graph = {name: _imports(tree) for name, tree in _modules().items()}
    done: set[str] = set()

    def visit(name: str, path: tuple[str, ...]) -> None:
        assert name not in path, " -> ".join((*path, name))
        if name in done:
            return
        for dep in sorted(graph.get(name, ())):
            visit(dep, (*path, name))
        done.add(name)

    for name in graph:
        visit(name, ())
    assert "camera" in graph and graph["camera"] >= {"camera_geometry", "camera_look"}
