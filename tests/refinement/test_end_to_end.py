"""The acceptance run, offline: train V0 briefly, summarize, propose (replay), review --approve,
retrain on the approved version; the lineage shows it. Then the same as one ``refine loop``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from asildrive.cli import app
from asildrive.rl.rewards.version import load_version

RUNNER = CliRunner()
BRIEF = ["--controller", "curve", "--episodes", "2", "--steps", "30"]


def _ok(*args: str) -> str:
    result = RUNNER.invoke(app, list(args))
    assert result.exit_code == 0, result.output
    assert "Traceback" not in result.output
    return result.output


def _column(train_dir: Path, name: str) -> list[str]:
    lines = [ln for ln in (train_dir / "episodes.csv").read_text().splitlines() if ln[:1] != "#"]
    index = lines[0].split(",").index(name)
    return [ln.split(",")[index] for ln in lines[1:]]


@pytest.fixture
def work(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.chdir(tmp_path)  # reward_versions/ is made here, as from a clean clone
    return tmp_path


def test_train_summarize_propose_review_retrain_history(work: Path) -> None:
    _ok("train", *BRIEF, "--reward", "v0", "--out", "runs/v0")
    _ok("refine", "summarize", "runs/v0")
    _ok("refine", "propose", "runs/v0/summary.json", "--provider", "replay")
    out = _ok("refine", "review", "runs/v0/proposal.json", "--approve", "--reviewer", "ci")
    assert "reward_versions/v0.r1.yaml" in out
    approved = load_version("v0.r1", (work / "reward_versions",))
    assert dict(approved.groups) == dict(load_version("v1").groups)
    _ok("train", *BRIEF, "--reward", "v0.r1", "--out", "runs/v0.r1")
    info = json.loads((work / "runs/v0.r1/train.json").read_text())
    assert info["reward"] == "v0.r1"
    assert info["reward_file"] == str((work / "reward_versions/v0.r1.yaml").resolve())
    _ok("refine", "summarize", "runs/v0.r1")
    summary = json.loads((work / "runs/v0.r1/summary.json").read_text())
    assert summary["reward_version"] == "v0.r1" and summary["episodes"] == 2
    # same seeds, same untrained policy: same episodes, scored by the new weights
    assert _column(work / "runs/v0", "steps") == _column(work / "runs/v0.r1", "steps")
    assert _column(work / "runs/v0", "return") != _column(work / "runs/v0.r1", "return")
    history = _ok("refine", "history")
    assert "v0 -> v0.r1" in history and "v0 -> v1 -> v2 -> v3" in history


def test_refine_loop_two_rounds(work: Path) -> None:
    _ok("train", *BRIEF, "--reward", "v0", "--out", "runs/v0")
    args = ["refine", "loop", "runs/v0", "--iterations", "2", "--provider", "replay"]
    out = _ok(*args, "--approve", "--steps", "30", "--reviewer", "ci")
    assert "round 1: v0.r1" in out and "round 2: v0.r2" in out and "before" in out
    folder = work / "reward_versions"
    assert load_version("v0.r2", (folder,)).parent == "v0.r1"
    assert dict(load_version("v0.r2", (folder,)).groups) == dict(load_version("v2").groups)
    assert (work / "runs/v0.r2/episodes.csv").exists()
    assert "v0 -> v0.r1 -> v0.r2" in _ok("refine", "history")


def test_refine_loop_stops_on_rejection(work: Path) -> None:
    _ok("train", *BRIEF, "--reward", "v0", "--out", "runs/v0")
    result = RUNNER.invoke(
        app, ["refine", "loop", "runs/v0", "--provider", "offline"], input="reject\nno\n"
    )
    assert result.exit_code == 0, result.output
    assert "rejected" in result.output and not list((work / "reward_versions").glob("*.yaml"))
