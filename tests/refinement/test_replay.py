"""The replay provider reproduces the paper's three GPT-5.2 evaluations (Appendix B) exactly."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from asildrive.refinement.critique import parse_answer
from asildrive.refinement.errors import ProviderError
from asildrive.refinement.propose import propose
from asildrive.refinement.providers.base import Request
from asildrive.refinement.providers.replay import ReplayProvider, shipped_recordings
from asildrive.rl.rewards.version import load_version

PAPER_TEX = Path(__file__).resolve().parents[3] / "shared" / "paper.tex"
# Appendix B, "Applied the ... weights" of V1, V2 and V3 (lane, smoothness, curve, safety, progress)
PAPER = {
    "v1": {"lane_keeping": 0.75, "smoothness": 0.80, "curve_tracking": 0.85, "safety": 1.00,
           "progress": 0.25},
    "v2": {"lane_keeping": 0.60, "smoothness": 0.25, "curve_tracking": 0.90, "safety": 1.00,
           "progress": 0.80},
    "v3": {"lane_keeping": 0.75, "smoothness": 0.45, "curve_tracking": 1.00, "safety": 1.00,
           "progress": 0.55},
}  # fmt: skip
ROUNDS = {1: ("v0", "v1"), 2: ("v1", "v2"), 3: ("v2", "v3")}


def _replay(round_: int, version: str) -> dict[str, float]:
    request = Request("reward", "s", "u", {"round": round_})
    answer = ReplayProvider().complete(request)
    assert answer.model == "gpt-5.2 (recorded)"
    return dict(parse_answer(answer.text, load_version(version)).weights)


@pytest.mark.parametrize("round_", sorted(ROUNDS))
def test_replayed_weights_are_the_shipped_versions_and_the_papers(round_: int) -> None:
    critiqued, became = ROUNDS[round_]
    weights = _replay(round_, critiqued)
    assert weights == dict(load_version(became).groups)  # exactly, not approximately
    assert weights == PAPER[became]


@pytest.mark.skipif(not PAPER_TEX.exists(), reason="the paper is not beside the repo")
def test_the_table_above_is_what_the_paper_says() -> None:
    text = PAPER_TEX.read_text()
    names = {"lane": "lane_keeping", "curve": "curve_tracking"}
    found = []
    for block in re.findall(r"Applied the [^:]*weights:(.{0,300})", text, re.DOTALL):
        pairs = re.findall(r"\\textit\{(\w+)\}\s*=\s*([0-9]+\.[0-9]+)", block)
        found.append({names.get(k, k): float(v) for k, v in pairs})
    assert found == [PAPER["v1"], PAPER["v2"], PAPER["v3"]]


def test_recordings_carry_the_papers_words() -> None:
    recs = {r["name"]: r for r in shipped_recordings() if r["task"] == "reward"}
    assert sorted(recs) == ["v0_to_v1", "v1_to_v2", "v2_to_v3"]
    assert recs["v0_to_v1"]["answer"]["worst_problem"] == "curve_tracking"
    assert recs["v1_to_v2"]["answer"]["root_cause"].startswith("Reward scale/shape imbalance")
    assert recs["v2_to_v3"]["answer"]["priority_fixes"][0] == "Make curve tracking 'non-optional'"
    if PAPER_TEX.exists():
        paper = _words(re.sub(r"\\texttt\{([^}]*)\}", r"\1", PAPER_TEX.read_text()))
        for rec in recs.values():
            texts = [*rec["answer"]["priority_fixes"], rec["answer"]["root_cause"]]
            for text in [*texts, rec["answer"]["summary"]]:
                assert _words(text) in paper


def _words(text: str) -> str:
    return " ".join(re.findall(r"[a-z0-9]+", text.replace("\\_", "_").lower()))


def test_a_round_without_a_recording_says_so() -> None:
    with pytest.raises(ProviderError, match=r"no recorded answer for round 4 .*--recording"):
        ReplayProvider().complete(Request("reward", "s", "u", {"round": 4}))


def test_a_recording_file_can_be_served(summary_file: Path, tmp_path: Path) -> None:
    (first,) = [r for r in shipped_recordings() if r.get("name") == "v0_to_v1"]
    answer = json.loads(json.dumps(first["answer"]))
    answer["reward_adjustments"]["progress"] = 0.5
    rec = tmp_path / "mine.json"
    rec.write_text(json.dumps({"name": "mine", "task": "reward", "model": "x", "answer": answer}))
    data = json.loads(propose(summary_file, ReplayProvider(rec)).read_text())
    assert data["answer"]["reward_adjustments"]["progress"] == 0.5
    assert data["answer_meta"]["recording"] == "mine"


def test_the_replayed_proposal_for_v0_is_round_1(summary_file: Path) -> None:
    data = json.loads(propose(summary_file, ReplayProvider()).read_text())
    assert data["parent"]["version"] == "v0" and data["parent"]["round"] == 1
    assert data["answer"]["reward_adjustments"] == PAPER["v1"]
    assert data["prompt"]["sha256"] and "Prompt" not in data["prompt"]["user"][:10]


def test_the_recordings_are_package_data() -> None:
    text = (Path(__file__).resolve().parents[2] / "pyproject.toml").read_text()
    assert '"refinement/recordings/*.json"' in text
