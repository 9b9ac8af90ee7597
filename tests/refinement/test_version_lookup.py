"""Approved versions are found by name in a versions folder; the shipped ones stay first."""

from __future__ import annotations

from pathlib import Path

import pytest

from asildrive.rl.rewards.version import (
    RewardVersionError,
    is_shipped,
    load_version,
    version_file,
    version_names,
    versions_dir,
)


def _write(folder: Path, name: str, parent: str = "v0") -> Path:
    text = (versions_dir() / "v0.yaml").read_text().replace("version: v0", f"version: {name}")
    path = folder / f"{name}.yaml"
    path.write_text(text.replace("parent: null", f"parent: {parent}"))
    return path


def test_names_in_a_versions_folder(tmp_path: Path) -> None:
    path = _write(tmp_path, "v0.r1")
    assert version_file("v0.r1", (tmp_path,)) == path
    assert load_version("v0.r1", (tmp_path,)).parent == "v0"
    assert version_names((tmp_path,)) == ["v0", "v1", "v2", "v3", "v0.r1"]
    assert is_shipped(version_file("v1")) and not is_shipped(path)


def test_a_folder_cannot_shadow_a_shipped_version(tmp_path: Path) -> None:
    _write(tmp_path, "v1")
    assert is_shipped(version_file("v1", (tmp_path,)))


@pytest.mark.parametrize("name", ["v0.r1", "../v0", "/etc/passwd"])
def test_unknown_or_odd_names_list_the_choices(tmp_path: Path, name: str) -> None:
    with pytest.raises(RewardVersionError, match="choose from: v0, v1, v2, v3"):
        load_version(name, (tmp_path,))
