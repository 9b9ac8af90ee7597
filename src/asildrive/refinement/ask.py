"""Ask a provider with bounded retries: every answer is validated, a rejected one never used.

A rejected answer (malformed, truncated, out of range) is recorded with its reason and the
provider is asked again, told why; a transport failure is retried after a short pause unless
it cannot succeed (a refused key). After ``attempts`` tries without a valid answer the whole
request is rejected with every reason.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from typing import Any

from asildrive.refinement.errors import AnswerError, ProviderError
from asildrive.refinement.providers.base import Answer, Provider, Request

ATTEMPTS = 3
BACKOFF_S = 1.0  # pause before retrying a transport failure, times the attempt number


@dataclasses.dataclass(frozen=True)
class Outcome:
    answer: Answer | None
    parsed: Any
    attempts: tuple[dict[str, Any], ...]

    @property
    def ok(self) -> bool:
        return self.answer is not None

    def reasons(self) -> str:
        return "; ".join(
            f"{a['attempt']}: {a['rejected']}" for a in self.attempts if "rejected" in a
        )


def ask(
    provider: Provider,
    request: Request,
    parse: Callable[[str], Any],
    attempts: int = ATTEMPTS,
) -> Outcome:
    """The first valid answer in at most ``attempts`` tries (``Outcome.ok``), with the log."""
    log: list[dict[str, Any]] = []
    for n in range(1, max(attempts, 1) + 1):
        raw = ""
        try:
            answer = provider.complete(request)
            raw = answer.text
            parsed = parse(raw)
        except AnswerError as exc:
            raw = exc.raw or raw
            log.append({"attempt": n, "raw": raw, "rejected": str(exc)})
            request = request.retry(raw, str(exc))
            continue
        except ProviderError as exc:
            log.append({"attempt": n, "raw": "", "rejected": str(exc)})
            if not exc.retryable:
                break
            if n < attempts:
                time.sleep(BACKOFF_S * n)
            continue
        log.append({"attempt": n, "raw": raw, "model": answer.model, "accepted": True})
        return Outcome(answer, parsed, tuple(log))
    return Outcome(None, None, tuple(log))
