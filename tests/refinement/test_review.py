"""The human gate: approval writes a new version with provenance, never over an existing one."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from asildrive.cli import app
from asildrive.refinement.errors import AnswerError, RefineError
from asildrive.refinement.propose import propose
from asildrive.refinement.providers.replay import ReplayProvider
from asildrive.refinement.review import (
    approve,
    edited,
    load_review,
    next_name,
    parse_edits,
    reject,
)
from asildrive.rl.rewards.version import load_version, versions_dir

RUNNER = CliRunner()


@pytest.fixture
def proposal(summary_file: Path) -> Path:
    return propose(summary_file, ReplayProvider())


def test_approval_writes_v0_r1_with_provenance(proposal: Path, tmp_path: Path) -> None:
    shipped = {p.name: p.read_bytes() for p in versions_dir().glob("*.yaml")}
    folder = tmp_path / "versions"
    path = approve(load_review(proposal), "alice", folder, {})
    assert path == folder / "v0.r1.yaml"
    v = load_version("v0.r1", (folder,))
    assert v.parent == "v0" and dict(v.groups) == dict(load_version("v1").groups)
    assert [t.name for t in v.terms] == [t.name for t in load_version("v0").terms]
    p = v.provenance
    assert p["provider"] == "replay" and p["model"] == "gpt-5.2 (recorded)"
    assert p["reviewer"] == "alice" and p["reviewed_at"] and p["round"] == 1
    assert len(p["prompt_sha256"]) == 64 and p["raw_answer"].startswith("{")
    assert p["priority_fixes"][0].startswith("Strongly penalize steering oscillations")
    assert {p.name: p.read_bytes() for p in versions_dir().glob("*.yaml")} == shipped
    log = [json.loads(ln) for ln in (folder / "reviews.jsonl").read_text().splitlines()]
    assert log[0]["decision"] == "approve" and log[0]["version"] == "v0.r1"


def test_names_never_overwrite(proposal: Path, tmp_path: Path) -> None:
    review = load_review(proposal)
    first = approve(review, "a", tmp_path, {})
    second = approve(review, "a", tmp_path, {})
    assert (first.stem, second.stem) == ("v0.r1", "v0.r2")
    assert next_name("v0.r2", tmp_path) == "v0.r3"
    assert next_name("v3", tmp_path) == "v3.r1"


def test_edits_are_validated_like_answers(proposal: Path, tmp_path: Path) -> None:
    review = load_review(proposal)
    edits = parse_edits(["progress=0.4", "progress.per_m=2"])
    path = approve(review, "a", tmp_path, edits)
    v = load_version(str(path))
    assert v.groups["progress"] == 0.4
    assert next(t for t in v.terms if t.name == "progress").params["per_m"] == 2.0
    assert v.provenance["edits"] == {"progress": 0.4, "progress.per_m": 2.0}
    with pytest.raises(AnswerError, match=r"edit rejected: weight safety = 9\.0 is out of range"):
        edited(review, {"safety": 9.0})
    with pytest.raises(RefineError, match="unknown edit 'speed'"):
        edited(review, {"speed": 1.0})
    with pytest.raises(RefineError, match="not KEY=NUMBER"):
        parse_edits(["progress=lots"])


def test_a_changed_parent_or_a_tampered_answer_is_refused(proposal: Path) -> None:
    data = json.loads(proposal.read_text())
    data["answer"]["reward_adjustments"]["progress"] = 5.0
    proposal.write_text(json.dumps(data))
    with pytest.raises(AnswerError, match="out of range"):
        load_review(proposal)
    data["parent"]["sha256"] = "0" * 64
    proposal.write_text(json.dumps(data))
    with pytest.raises(RefineError, match="changed since the proposal"):
        load_review(proposal)


def test_rejection_writes_no_version(proposal: Path, tmp_path: Path) -> None:
    reject(load_review(proposal), "bob", tmp_path, "progress too low")
    assert not list(tmp_path.glob("*.yaml"))
    entry = json.loads((tmp_path / "reviews.jsonl").read_text())
    assert entry["decision"] == "reject" and entry["reason"] == "progress too low"


def test_cli_review_shows_the_change_and_approves(proposal: Path, tmp_path: Path) -> None:
    folder = str(tmp_path / "v")
    args = ["refine", "review", str(proposal), "--versions-dir", folder, "--reviewer", "carol"]
    result = RUNNER.invoke(app, [*args, "--approve"])
    assert result.exit_code == 0, result.output
    assert "lane_keeping" in result.output and "0.75" in result.output
    assert "priority fixes (notes for the engineer" in result.output
    assert "wrote" in result.output and "v0.r1.yaml" in result.output


def test_cli_review_prompts_when_not_told(proposal: Path, tmp_path: Path) -> None:
    args = ["refine", "review", str(proposal), "--versions-dir", str(tmp_path)]
    result = RUNNER.invoke(app, args, input="reject\nnot convinced\n")
    assert result.exit_code == 0 and "rejected: nothing written" in result.output
    result = RUNNER.invoke(app, args, input="edit\n\n\n\n\n0.3\nprogress.per_m=1.5\ny\n")
    assert result.exit_code == 0, result.output
    v = yaml.safe_load((tmp_path / "v0.r1.yaml").read_text())
    assert v["groups"]["progress"] == 0.3 and v["terms"][2]["params"]["per_m"] == 1.5
    result = RUNNER.invoke(app, args, input="approve\n")
    assert result.exit_code == 0 and (tmp_path / "v0.r2.yaml").exists()


def test_cli_review_edit_out_of_range_is_one_line(proposal: Path, tmp_path: Path) -> None:
    args = ["refine", "review", str(proposal), "--versions-dir", str(tmp_path), "--approve"]
    result = RUNNER.invoke(app, [*args, "--set", "smoothness=3"])
    assert result.exit_code == 2 and "out of range" in result.output
    assert "Traceback" not in result.output and not list(tmp_path.glob("*.yaml"))
