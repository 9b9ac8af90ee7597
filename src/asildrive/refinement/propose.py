"""``refine propose``: a summary and its reward version -> the paper's prompt -> a proposal file.

The proposal holds everything the review and the provenance need: the summary, the parent
version (name, file, SHA-256, round, weights, terms), the prompt and its hash, the provider and
model, every attempt (rejected ones with their reasons) and the validated answer. A request
without a valid answer is written with ``status: rejected`` and raises; review refuses it.
"""

from __future__ import annotations

import datetime as dt
import hashlib
import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from asildrive.refinement.ask import ATTEMPTS, ask
from asildrive.refinement.critique import parse_answer
from asildrive.refinement.errors import AnswerError, RefineError
from asildrive.refinement.lineage import round_of
from asildrive.refinement.prompt import reward_prompt
from asildrive.refinement.providers.base import Provider, Request
from asildrive.refinement.summary import SCHEMA as SUMMARY_SCHEMA
from asildrive.rl.rewards.version import RewardVersion, load_version, parse_version

SCHEMA = "asildrive.refine.proposal/1"


def read_json(path: Path, what: str) -> dict[str, Any]:
    """A JSON object from ``path``; one-line errors for a missing or malformed file."""
    path = Path(path)
    if not path.is_file():
        raise RefineError(f"no such {what}: {path}")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as exc:
        raise RefineError(f"cannot read {path}: {exc}") from None
    except json.JSONDecodeError as exc:
        raise RefineError(f"{path}:{exc.lineno}: malformed JSON ({exc.msg})") from None
    if not isinstance(data, dict):
        raise RefineError(f"{path}: a {what} is a JSON object")
    return data


def load_summary(path: Path) -> dict[str, Any]:
    data = read_json(path, "summary")
    if data.get("schema") != SUMMARY_SCHEMA:
        raise RefineError(f"{path} is not a summary (run 'asildrive refine summarize TRAIN_DIR')")
    return data


def current_version(
    summary: Mapping[str, Any], reward: str | None, search: Sequence[Path]
) -> RewardVersion:
    """The version the summarised run was trained with (``reward`` overrides it)."""
    if reward:
        return load_version(reward, search)
    recorded = summary.get("reward_file")
    if recorded and Path(recorded).is_file():
        return parse_version(Path(recorded))
    name = summary.get("reward_version")
    if not name:
        raise RefineError("the summary names no reward version (a speed run?); pass --reward")
    return load_version(str(name), search)


def context(
    summary: Mapping[str, Any], version: RewardVersion, search: Sequence[Path]
) -> dict[str, Any]:
    """What the non-chat providers read: the summary, the weights and the round."""
    return {
        "summary": dict(summary),
        "groups": dict(version.groups),
        "round": round_of(version, search),
    }


def propose(
    summary_path: Path,
    provider: Provider,
    *,
    out: Path | None = None,
    reward: str | None = None,
    search: Sequence[Path] = (),
    attempts: int = ATTEMPTS,
) -> Path:
    """Ask ``provider`` for a critique of the summary; the proposal file written."""
    summary = load_summary(summary_path)
    version = current_version(summary, reward, search)
    prompt = reward_prompt(summary, version)
    request = Request("reward", prompt.system, prompt.user, context(summary, version, search))
    outcome = ask(provider, request, lambda text: parse_answer(text, version), attempts)
    path = Path(out) if out else Path(summary_path).parent / "proposal.json"
    data = {
        "schema": SCHEMA,
        "status": "valid" if outcome.ok else "rejected",
        "created": now(),
        "summary_file": str(summary_path),
        "summary": summary,
        "parent": _parent(version, request.context["round"]),
        "provider": provider.name,
        "model": outcome.answer.model if outcome.answer else provider.model,
        "answer_meta": dict(outcome.answer.meta) if outcome.answer else {},
        "prompt": {"sha256": prompt.sha256, "system": prompt.system, "user": prompt.user},
        "attempts": list(outcome.attempts),
        "raw_answer": outcome.answer.text if outcome.answer else None,
        "answer": outcome.parsed.to_data() if outcome.ok else None,
    }
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data, indent=2, ensure_ascii=False) + "\n")
    if not outcome.ok:
        raise AnswerError(
            f"no valid answer from {provider.name} in {len(outcome.attempts)} attempt(s), "
            f"nothing proposed ({outcome.reasons()}); attempts recorded in {path}"
        )
    return path


def _parent(version: RewardVersion, round_: int) -> dict[str, Any]:
    source = Path(version.source)
    return {
        "version": version.name,
        "file": str(source.resolve()),
        "sha256": file_sha256(source),
        "round": round_,
        "groups": dict(version.groups),
        "terms": [
            {"term": t.name, "weight": t.weight, "params": dict(t.params)} for t in version.terms
        ],
    }


def file_sha256(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def now() -> str:
    return dt.datetime.now(dt.UTC).replace(microsecond=0).isoformat()
