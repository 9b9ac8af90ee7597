"""``refine review``: the human gate between a proposal and a new reward version.

The review shows the proposed weights and parameters against the parent version and the
priority fixes as notes (structural changes need code; nothing here writes a term). Approval
writes a new version ``<base>.r<N>`` (``v0.r1``, then ``v0.r2`` ...) into the versions folder,
never over an existing file and never over the shipped ``v0`` ... ``v3``: new weights on V0's
terms are not the paper's V1, whose new terms an engineer wrote. Every decision is appended to
``reviews.jsonl`` in that folder.
"""

from __future__ import annotations

import dataclasses
import inspect
import json
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml

from asildrive.refinement.critique import Critique, validate
from asildrive.refinement.errors import AnswerError, RefineError
from asildrive.refinement.propose import SCHEMA, file_sha256, now, read_json
from asildrive.rl.rewards.terms import GROUPS, TERMS
from asildrive.rl.rewards.version import RewardVersion, parse_version

DEFAULT_DIR = Path("reward_versions")
REVIEWS = "reviews.jsonl"
_ROUND = re.compile(r"^(?P<base>.+?)((?:\.r\d+)*)\.r(?P<n>\d+)$")


@dataclasses.dataclass(frozen=True)
class Review:
    """A proposal ready to be judged: its file, data, parent version and critique."""

    path: Path
    proposal: Mapping[str, Any]
    parent: RewardVersion
    critique: Critique

    def weight_rows(self) -> list[tuple[str, float, float]]:
        return [(g, self.parent.groups[g], self.critique.weights[g]) for g in GROUPS]

    def param_rows(self) -> list[tuple[str, str, float, float]]:
        old = {t.name: t.params for t in self.parent.terms}
        return [
            (term, key, float(old[term].get(key, _default(term, key))), value)
            for term, values in self.critique.params.items()
            for key, value in values.items()
        ]


@dataclasses.dataclass(frozen=True)
class Decision:
    verdict: str  # approve | reject
    edits: Mapping[str, float] = dataclasses.field(default_factory=dict)
    reason: str = ""


def load_review(path: Path) -> Review:
    """A proposal file, checked: schema, status, unchanged parent, answer valid again."""
    data = read_json(path, "proposal")
    if data.get("schema") != SCHEMA:
        raise RefineError(f"{path} is not a proposal (run 'asildrive refine propose SUMMARY')")
    if data.get("status") != "valid":
        raise RefineError(f"{path} holds a rejected request, nothing to review (propose again)")
    parent_info = data.get("parent") or {}
    parent_path = Path(str(parent_info.get("file", "")))
    if not parent_path.is_file():
        raise RefineError(f"{path}: the parent version file {parent_path} is gone")
    if file_sha256(parent_path) != parent_info.get("sha256"):
        raise RefineError(f"{path}: {parent_path} changed since the proposal (propose again)")
    parent = parse_version(parent_path)
    try:
        critique = validate(data.get("answer"), parent)
    except AnswerError as exc:
        raise AnswerError(f"{path}: the proposal's answer is invalid: {exc}") from None
    return Review(Path(path), data, parent, critique)


def parse_edits(items: Sequence[str]) -> dict[str, float]:
    """``group=value`` or ``term.param=value`` strings as a mapping."""
    edits: dict[str, float] = {}
    for item in items:
        key, sep, value = item.partition("=")
        try:
            edits[key.strip()] = float(value)
        except ValueError:
            sep = ""
        if not sep or not key.strip():
            raise RefineError(f"edit {item!r} is not KEY=NUMBER (KEY: a group or TERM.PARAM)")
    return edits


def edited(review: Review, edits: Mapping[str, float]) -> Review:
    """``review`` with the engineer's edits applied and validated like an answer."""
    if not edits:
        return review
    data = review.critique.to_data()
    for key, value in edits.items():
        if key in GROUPS:
            data["reward_adjustments"][key] = value
        elif "." in key:
            term, param = key.split(".", 1)
            data["parameter_adjustments"].setdefault(term, {})[param] = value
        else:
            raise RefineError(f"unknown edit {key!r} (groups: {', '.join(GROUPS)}; or TERM.PARAM)")
    try:
        critique = validate(data, review.parent)
    except AnswerError as exc:
        raise AnswerError(f"edit rejected: {exc}") from None
    return dataclasses.replace(review, critique=critique)


def next_name(parent: str, folder: Path) -> str:
    """``<base>.r<N>``: N one past the parent's round and every approved round of that base."""
    match = _ROUND.match(parent)
    base, n = (match["base"], int(match["n"])) if match else (parent, 0)
    for path in Path(folder).glob(f"{base}.r*.yaml"):
        other = _ROUND.match(path.stem)
        if other and other["base"] == base:
            n = max(n, int(other["n"]))
    return f"{base}.r{n + 1}"


def approve(review: Review, reviewer: str, folder: Path, edits: Mapping[str, float]) -> Path:
    """Write the approved version into ``folder``; its path."""
    final = edited(review, edits)
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    name = next_name(review.parent.name, folder)
    path = folder / f"{name}.yaml"
    text = _header(final, name) + yaml.safe_dump(
        _version_data(final, name, reviewer, dict(edits)),
        sort_keys=False,
        allow_unicode=True,
        width=100,
    )
    with path.open("x", encoding="utf-8") as handle:  # never overwrite
        handle.write(text)
    parse_version(path)  # what was written loads
    _log(folder, review, "approve", reviewer, version=name, edits=dict(edits))
    return path


def reject(review: Review, reviewer: str, folder: Path, reason: str) -> None:
    """Record a rejection; nothing else is written."""
    Path(folder).mkdir(parents=True, exist_ok=True)
    _log(Path(folder), review, "reject", reviewer, reason=reason)


def _log(folder: Path, review: Review, decision: str, reviewer: str, **extra: Any) -> None:
    entry = {"time": now(), "proposal": str(review.path), "decision": decision}
    entry |= {"reviewer": reviewer, "parent": review.parent.name, **extra}
    with (folder / REVIEWS).open("a", encoding="utf-8") as handle:
        handle.write(json.dumps(entry) + "\n")


def _version_data(
    review: Review, name: str, reviewer: str, edits: dict[str, float]
) -> dict[str, Any]:
    p, c = review.proposal, review.critique
    terms = []
    for t in review.parent.terms:
        params = {**t.params, **c.params.get(t.name, {})}
        term: dict[str, Any] = {"term": t.name, "weight": t.weight}
        terms.append(term | ({"params": params} if params else {}))
    problem = c.worst_problem or c.root_cause
    return {
        "version": name,
        "parent": review.parent.name,
        "description": f"{review.parent.name}'s terms with reviewed weights: {problem}"[:200],
        "groups": dict(c.weights),
        "terms": terms,
        "provenance": {
            "source": "llm" if p.get("provider") in ("openai", "anthropic", "replay") else "tool",
            "provider": p.get("provider"),
            "model": p.get("model"),
            "reviewed": "human",
            "reviewer": reviewer,
            "reviewed_at": now(),
            "round": (p.get("parent") or {}).get("round"),
            "parent_file": (p.get("parent") or {}).get("file"),
            "parent_sha256": (p.get("parent") or {}).get("sha256"),
            "prompt_sha256": (p.get("prompt") or {}).get("sha256"),
            "proposal": str(review.path),
            "summary": p.get("summary_file"),
            "recording": (p.get("answer_meta") or {}).get("recording", ""),
            "edits": edits,
            "priority_fixes": list(c.priority_fixes),
            "raw_answer": p.get("raw_answer"),
            "rejected_attempts": [a["rejected"] for a in p.get("attempts", []) if "rejected" in a],
        },
    }


def _header(review: Review, name: str) -> str:
    p = review.proposal
    return (
        f"# {name}: {review.parent.name}'s terms with the weights of a reviewed critique by "
        f"{p.get('provider')} ({p.get('model')}).\n"
        "# Written by 'asildrive refine review'; the priority fixes under provenance are notes, "
        "not applied.\n"
    )


def _default(term: str, key: str) -> float:
    default = inspect.signature(TERMS[term][1]).parameters[key].default
    return float(default) if isinstance(default, (int, float)) else float("nan")
