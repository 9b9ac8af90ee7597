"""The offline analyzer: deterministic, in the critique schema, and plainly not an LLM."""

from __future__ import annotations

import json
from pathlib import Path

from typer.testing import CliRunner

from asildrive.cli import app
from asildrive.refinement.critique import parse_answer
from asildrive.refinement.propose import load_summary, propose
from asildrive.refinement.providers import make_provider
from asildrive.refinement.providers.offline import OfflineAnalyzer, analyze, scores
from asildrive.rl.rewards.version import load_version


def test_deterministic_and_valid(summary_file: Path) -> None:
    summary = load_summary(summary_file)
    groups = dict(load_version("v0").groups)
    first, second = analyze(summary, groups), analyze(summary, groups)
    assert first == second
    critique = parse_answer(json.dumps(first), load_version("v0"))
    assert critique.worst_problem == max(scores(summary), key=scores(summary).get)
    assert "not an LLM" in critique.summary
    assert critique.weights[critique.worst_problem] == groups[critique.worst_problem] + 0.15


def test_it_is_the_default_without_keys(summary_file: Path) -> None:
    assert isinstance(make_provider(None, env={}), OfflineAnalyzer)
    result = CliRunner().invoke(app, ["refine", "propose", str(summary_file)])
    assert result.exit_code == 0, result.output
    data = json.loads((summary_file.parent / "proposal.json").read_text())
    assert data["provider"] == "offline" and "not an LLM" in data["model"]


def test_safety_stays_at_least_one(summary_file: Path, tmp_path: Path) -> None:
    path = propose(summary_file, OfflineAnalyzer(), reward="v1", out=tmp_path / "p.json")
    weights = json.loads(path.read_text())["answer"]["reward_adjustments"]
    assert weights["safety"] >= 1.0
