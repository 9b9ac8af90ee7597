"""Imports flow one way (issue 12): no module imports from a layer above its own, and the
import graph has no cycle. Every import counts, function-local ones too; only the bodies of
``if TYPE_CHECKING:`` blocks are exempt. The layers, lowest first, are those of
docs/architecture.md."""

from __future__ import annotations

import ast
from pathlib import Path

import asildrive

SRC = Path(asildrive.__file__).parent

LAYERS: tuple[tuple[str, ...], ...] = (
    ("messages", "numeric", "frozen", "defaults", "errors", "serialization", "corridor"),
    ("knowledge",),
    ("agents",),
    ("orchestrator",),
    ("control",),
    ("stack", "explain", "examples"),
    ("world",),
    ("perception",),
    ("episode",),
    ("drivers",),
    ("evaluation", "rl"),
    ("replay", "report", "bench", "export"),
    ("refinement",),
    ("cli",),
)
RANK = {name: i for i, names in enumerate(LAYERS) for name in names}


def module_name(path: Path) -> str:
    parts = path.relative_to(SRC.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _is_type_checking(node: ast.If) -> bool:
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _is_module(name: str) -> bool:
    parts = name.split(".")[1:]
    return (SRC.joinpath(*parts).with_suffix(".py")).is_file() or (
        SRC.joinpath(*parts, "__init__.py")
    ).is_file()


def imports_of(path: Path) -> set[str]:
    """The asildrive modules ``path`` imports (resolved relative imports included)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    own = module_name(path) if path.is_relative_to(SRC) else ""
    package = own if path.name == "__init__.py" else own.rpartition(".")[0]
    found: set[str] = set()

    def visit(node: ast.AST) -> None:
        if isinstance(node, ast.If) and _is_type_checking(node):
            for child in node.orelse:
                visit(child)
            return
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*anchor, base] if base else anchor)
            for a in node.names:  # ``from package import module`` imports the module
                sub = f"{base}.{a.name}"
                found.add(sub if _is_module(sub) else base)
        for child in ast.iter_child_nodes(node):
            visit(child)

    visit(tree)
    return {m for m in found if m == "asildrive" or m.startswith("asildrive.")}


def layer_of(module: str) -> int | None:
    parts = module.split(".")
    return RANK.get(parts[1]) if len(parts) > 1 else None


def graph() -> dict[str, set[str]]:
    modules = {module_name(p): p for p in SRC.rglob("*.py")}
    edges = {}
    for name, path in modules.items():
        targets = set()
        for imported in imports_of(path):
            while imported not in modules and "." in imported:
                imported = imported.rpartition(".")[0]  # a name inside a module
            if imported in modules and imported != name:
                targets.add(imported)
        edges[name] = targets
    return edges


def test_every_package_has_a_layer() -> None:
    tops = {
        module_name(p).split(".")[1]
        for p in SRC.rglob("*.py")
        if p.parent != SRC or p.name != "__init__.py"
    }
    assert tops - set(RANK) == set(), "give these a layer in LAYERS and docs/architecture.md"


def test_no_module_imports_from_a_layer_above() -> None:
    upward = [
        f"{a} ({LAYERS[layer_of(a)][0]}) -> {b} ({LAYERS[layer_of(b)][0]})"
        for a, targets in graph().items()
        for b in sorted(targets)
        if layer_of(a) is not None and layer_of(b) is not None and layer_of(b) > layer_of(a)
    ]
    assert not upward, "\n".join(upward)


def test_the_import_graph_has_no_cycle() -> None:
    edges = graph()
    state: dict[str, int] = {}
    cycles: list[list[str]] = []

    def walk(node: str, stack: list[str]) -> None:
        state[node] = 1
        for nxt in sorted(edges[node]):
            if state.get(nxt) == 1:
                cycles.append([*stack[stack.index(nxt) :], nxt])
            elif nxt not in state:
                walk(nxt, [*stack, nxt])
        state[node] = 2

    for node in sorted(edges):
        if node not in state:
            walk(node, [node])
    assert not cycles, "\n".join(" -> ".join(c) for c in cycles[:10])


def test_the_checker_sees_local_imports_and_skips_type_checking(tmp_path: Path) -> None:
    module = tmp_path / "m.py"
    module.write_text(
        "from typing import TYPE_CHECKING\n"
        "if TYPE_CHECKING:\n    from asildrive.cli import app\n"
        "def f():\n    from asildrive.episode import Episode\n"
    )
    assert imports_of(module) == {"asildrive.episode"}
