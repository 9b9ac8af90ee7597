"""``refine loop``: summarize -> propose -> review -> train -> evaluate, K times.

Each round summarises the current train folder, asks the provider, hands the proposal to
``decide`` (the human gate: the CLI prompts, or approves when ``--approve`` was given), trains
the approved version with the same episodes, ticks and seed into ``OUT/<version>/``, and
summarises the new run for the before/after figures. A rejection ends the loop.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from asildrive.defaults import EPISODE_TICKS
from asildrive.refinement.errors import RefineError
from asildrive.refinement.propose import propose
from asildrive.refinement.providers.base import Provider
from asildrive.refinement.review import (
    Decision,
    Review,
    approve,
    load_review,
    next_name,
    reject,
)
from asildrive.refinement.summary import write_summary

FIGURES = (
    "steering_oscillations",
    "steering_smoothness",
    "curve_steering_oscillations",
    "avg_lane_error",
    "progress_m",
)


@dataclasses.dataclass(frozen=True)
class LoopSettings:
    out_dir: Path
    versions_dir: Path
    reviewer: str
    episodes: int | None = None  # default: the first train folder's
    steps: int = EPISODE_TICKS
    last: int = 200


@dataclasses.dataclass(frozen=True)
class Round:
    number: int
    proposal: Path
    version: str | None  # None: rejected
    train_dir: Path | None
    figures: list[tuple[str, float, float]]


def run_loop(
    train_dir: Path,
    iterations: int,
    provider: Provider,
    decide: Callable[[Review], Decision],
    settings: LoopSettings,
    report: Callable[[Round], None] = lambda _round: None,
) -> list[Round]:
    """Run up to ``iterations`` rounds from ``train_dir``; each finished round is reported."""
    info = _train_info(train_dir)
    episodes = settings.episodes or int(info.get("requested") or info.get("episodes") or 1000)
    rounds: list[Round] = []
    current = Path(train_dir)
    for number in range(1, iterations + 1):
        done = _round(number, current, provider, decide, settings, episodes, info)
        rounds.append(done)
        report(done)
        if done.train_dir is None:
            break
        current = done.train_dir
    return rounds


def _round(
    number: int,
    train_dir: Path,
    provider: Provider,
    decide: Callable[[Review], Decision],
    s: LoopSettings,
    episodes: int,
    info: Mapping[str, Any],
) -> Round:
    from asildrive.rl.train import train

    summary_path = write_summary(train_dir, None, s.last)
    proposal = propose(summary_path, provider, search=(s.versions_dir,))
    review = load_review(proposal)
    decision = decide(review)
    if decision.verdict != "approve":
        reject(review, s.reviewer, s.versions_dir, decision.reason)
        return Round(number, proposal, None, None, [])
    new_dir = s.out_dir / next_name(review.parent.name, s.versions_dir)
    if new_dir.exists():
        raise RefineError(f"{new_dir} exists already; give another --out")
    name = approve(review, s.reviewer, s.versions_dir, decision.edits).stem
    seed = int(info.get("seed") or 0)
    train(
        "curve",
        name,
        episodes,
        new_dir,
        seed=seed,
        steps_per_episode=s.steps,
        versions=(s.versions_dir,),
    )
    after = write_summary(new_dir, None, s.last)
    before_data, after_data = _read(summary_path), _read(after)
    return Round(number, proposal, name, new_dir, compare(before_data, after_data))


def compare(before: Mapping[str, Any], after: Mapping[str, Any]) -> list[tuple[str, float, float]]:
    """The summary figures before and after: metric means and outcome shares."""
    rows = [(f, _mean(before, f), _mean(after, f)) for f in FIGURES]
    outcomes = sorted(set(before.get("outcomes", {})) | set(after.get("outcomes", {})))
    for outcome in outcomes:
        rows.append((f"share {outcome}", _share(before, outcome), _share(after, outcome)))
    return rows


def _mean(summary: Mapping[str, Any], key: str) -> float:
    value = summary.get(key) or {}
    return float(value.get("mean", float("nan"))) if isinstance(value, Mapping) else float("nan")


def _share(summary: Mapping[str, Any], outcome: str) -> float:
    counts = summary.get("outcomes") or {}
    return counts.get(outcome, 0) / max(sum(counts.values()), 1)


def _read(path: Path) -> dict[str, Any]:
    return json.loads(Path(path).read_text())


def _train_info(train_dir: Path) -> dict[str, Any]:
    path = Path(train_dir) / "train.json"
    return json.loads(path.read_text()) if path.exists() else {}
