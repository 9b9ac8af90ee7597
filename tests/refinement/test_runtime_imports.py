"""The LLM is offline only: no runtime package imports an LLM client or an HTTP client."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[2] / "src" / "asildrive"
RUNTIME = ("perception", "agents", "orchestrator", "control", "world", "knowledge")
RUNTIME_MODULES = ("stack.py", "episode.py", "messages.py")
FORBIDDEN = (
    "asildrive.refinement",
    "urllib.request",
    "http.client",
    "requests",
    "httpx",
    "openai",
    "anthropic",
)


def _imports(path: Path) -> set[str]:
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
            names |= {f"{node.module}.{a.name}" for a in node.names}
    return names


def _forbidden(names: set[str]) -> list[str]:
    return sorted(n for n in names for f in FORBIDDEN if n == f or n.startswith(f + "."))


def _runtime_files() -> list[Path]:
    files = [p for pkg in RUNTIME for p in sorted((SRC / pkg).rglob("*.py"))]
    return files + [SRC / m for m in RUNTIME_MODULES]


@pytest.mark.parametrize("path", _runtime_files(), ids=lambda p: str(p.relative_to(SRC)))
def test_runtime_modules_import_no_llm_client(path: Path) -> None:
    assert _forbidden(_imports(path)) == []


def test_the_scan_would_catch_one(tmp_path: Path) -> None:
    bad = tmp_path / "bad.py"
    bad.write_text(
        "import urllib.request\nfrom asildrive.refinement.providers import make_provider\n"
        "from http import client\nimport openai\n"
    )
    found = _forbidden(_imports(bad))
    assert "urllib.request" in found and "openai" in found and "http.client" in found
    assert "asildrive.refinement.providers" in found


def test_the_runtime_packages_are_all_there() -> None:
    assert all((SRC / pkg / "__init__.py").exists() for pkg in RUNTIME)
