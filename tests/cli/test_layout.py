"""The CLI package's shape (issue 12): small modules, no upward imports, a fast ``--help``."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import asildrive
import asildrive.cli

SRC = Path(asildrive.__file__).parent
CLI = Path(asildrive.cli.__file__).parent
MAX_LINES = 300
HEAVY = ("torch", "stable_baselines3", "gymnasium", "numpy", "yaml", "cv2", "libsumo", "sumolib")


def _imported(path: Path) -> set[str]:
    """The absolute module names ``path`` imports (at any depth of the module)."""
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
    return names


def test_every_cli_module_has_at_most_300_lines() -> None:
    sizes = {p.name: len(p.read_text(encoding="utf-8").splitlines()) for p in CLI.glob("*.py")}
    assert len(sizes) > 5, sizes  # the package, not one file
    too_long = {name: n for name, n in sizes.items() if n > MAX_LINES}
    assert not too_long, too_long


def test_no_module_outside_the_cli_imports_it() -> None:
    upward = [
        f"{p.relative_to(SRC)} imports {name}"
        for p in sorted(SRC.rglob("*.py"))
        if CLI not in p.parents
        for name in _imported(p)
        if name == "asildrive.cli" or name.startswith("asildrive.cli.")
    ]
    assert not upward, upward


def test_errors_is_the_bottom_layer() -> None:
    names = _imported(SRC / "errors.py")
    assert not [n for n in names if n == "asildrive" or n.startswith("asildrive.")], names


def test_importing_the_cli_loads_no_heavy_module() -> None:
    code = f"import sys, asildrive.cli; print(*(m for m in {HEAVY!r} if m in sys.modules))"
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120
    )
    assert done.stdout.strip() == "", f"asildrive.cli imports {done.stdout.strip()} eagerly"
