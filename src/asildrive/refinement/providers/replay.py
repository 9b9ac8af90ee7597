"""Recorded answers: the paper's three GPT-5.2 evaluations, so the loop runs offline.

The shipped recordings (``refinement/recordings/*.json``) are the evaluations of Appendix B,
transcribed: round 1 critiques V0 (its weights became V1), round 2 V1, round 3 V2. A reward
request is answered with the recording of its round (the parent's depth below ``v0`` plus one),
a rules request with the recorded rule generation; ``--recording FILE`` serves any other
recording of the same shape. Every recorded answer goes through the same validation as a live
one.
"""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path
from typing import Any

from asildrive.refinement.errors import ProviderError
from asildrive.refinement.providers.base import Answer, Request


def recordings_dir() -> Path:
    return Path(str(resources.files("asildrive.refinement") / "recordings"))


def load_recording(path: Path) -> dict[str, Any]:
    """One recording file: ``{"name", "task", "model", "answer", ...}``."""
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ProviderError(f"no such recording: {path}", retryable=False) from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ProviderError(f"{path}: not a JSON recording ({exc})", retryable=False) from None
    if not isinstance(data, dict) or "answer" not in data or "task" not in data:
        raise ProviderError(f"{path}: a recording needs 'task' and 'answer'", retryable=False)
    return data


def shipped_recordings() -> list[dict[str, Any]]:
    return [load_recording(p) for p in sorted(recordings_dir().glob("*.json"))]


class ReplayProvider:
    name = "replay"

    def __init__(self, recording: Path | None = None) -> None:
        self.recording = recording
        self.model = "recorded"

    def complete(self, request: Request) -> Answer:
        rec = self._pick(request)
        answer = rec["answer"]
        text = answer if isinstance(answer, str) else json.dumps(answer, ensure_ascii=False)
        meta = {"recording": rec.get("name", ""), "source": rec.get("source", "")}
        return Answer(text, f"{rec.get('model', 'unknown')} (recorded)", meta)

    def _pick(self, request: Request) -> dict[str, Any]:
        if self.recording is not None:
            rec = load_recording(self.recording)
            if rec["task"] != request.task:
                raise ProviderError(
                    f"{self.recording} records a {rec['task']!r} answer, not {request.task!r}",
                    retryable=False,
                )
            return rec
        recs = [r for r in shipped_recordings() if r["task"] == request.task]
        if request.task != "reward":
            if not recs:
                raise ProviderError(f"no recorded {request.task!r} answer", retryable=False)
            return recs[0]
        wanted = request.context.get("round")
        for rec in recs:
            if rec.get("round") == wanted:
                return rec
        rounds = ", ".join(f"{r['round']} ({r['critiqued']} -> {r['became']})" for r in recs)
        raise ProviderError(
            f"no recorded answer for round {wanted} (recorded rounds: {rounds}); "
            "pass --recording FILE",
            retryable=False,
        )
