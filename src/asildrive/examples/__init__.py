"""Shipped example perception states (the paper's reasoning examples, among others)."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from asildrive.errors import UserError


def example_names() -> list[str]:
    folder = resources.files("asildrive.examples") / "states"
    return sorted(Path(str(p)).stem for p in folder.iterdir() if str(p).endswith(".yaml"))


def example_path(name: str) -> Path:
    """The file of example ``name``; unknown names list the choices."""
    if name not in example_names():
        raise UserError(f"unknown example {name!r} (choose from: {', '.join(example_names())})")
    return Path(str(resources.files("asildrive.examples") / "states" / f"{name}.yaml"))
