"""refine history: the lineage V0 -> V1 -> ... and the approved versions with provenance."""

from __future__ import annotations

import json
from pathlib import Path

from typer.testing import CliRunner

from asildrive.cli import app
from asildrive.refinement.lineage import ancestors, history, round_of
from asildrive.refinement.propose import propose
from asildrive.refinement.providers.replay import ReplayProvider
from asildrive.refinement.review import approve, load_review
from asildrive.rl.rewards.version import load_version


def test_the_shipped_lineage() -> None:
    data = history(())
    assert data["chains"] == [["v0", "v1", "v2", "v3"]]
    assert [v.name for v in ancestors(load_version("v3"), ())] == ["v3", "v2", "v1", "v0"]
    assert round_of(load_version("v0"), ()) == 1 and round_of(load_version("v2"), ()) == 3


def test_history_shows_approved_versions(summary_file: Path, tmp_path: Path) -> None:
    approve(load_review(propose(summary_file, ReplayProvider())), "dana", tmp_path, {})
    data = history((tmp_path,))
    assert ["v0", "v0.r1"] in data["chains"]
    row = next(r for r in data["versions"] if r["version"] == "v0.r1")
    assert row["reviewer"] == "dana" and row["provider"] == "replay" and not row["shipped"]
    assert round_of(load_version("v0.r1", (tmp_path,)), (tmp_path,)) == 2
    result = CliRunner().invoke(app, ["refine", "history", "--versions-dir", str(tmp_path)])
    assert result.exit_code == 0 and "v0 -> v0.r1" in result.output
    assert "v0 -> v1 -> v2 -> v3" in result.output
    result = CliRunner().invoke(
        app, ["refine", "history", "--versions-dir", str(tmp_path), "--json"]
    )
    assert ["v0", "v0.r1"] in json.loads(result.output)["chains"]
