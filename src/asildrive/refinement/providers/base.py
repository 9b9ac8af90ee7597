"""What every provider takes and gives: a :class:`Request` in, an :class:`Answer` out.

``task`` is ``"reward"`` (a reward critique) or ``"rules"`` (candidate rules). ``turns`` holds the
earlier rejected answers with their reasons, so a chat provider can show the model why it is
asked again. ``context`` carries plain data for the providers that do not read text (the
offline analyzer reads the summary and the version; replay reads the round).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any, Protocol


@dataclasses.dataclass(frozen=True)
class Request:
    task: str
    system: str
    user: str
    context: Mapping[str, Any] = dataclasses.field(default_factory=dict)
    turns: tuple[tuple[str, str], ...] = ()  # (rejected answer, reason)

    def retry(self, answer: str, reason: str) -> Request:
        """This request again, with one more rejected answer and its reason."""
        return dataclasses.replace(self, turns=(*self.turns, (answer, reason)))


@dataclasses.dataclass(frozen=True)
class Answer:
    text: str
    model: str
    meta: Mapping[str, Any] = dataclasses.field(default_factory=dict)


class Provider(Protocol):
    name: str
    model: str

    def complete(self, request: Request) -> Answer:
        """One answer; raises ``AnswerError`` (rejected) or ``ProviderError`` (no answer)."""
        ...


def retry_message(reason: str) -> str:
    """What a chat model is told after a rejected answer."""
    return (
        f"Your answer was rejected: {reason}. Answer again with only the JSON object, "
        "in the format asked for."
    )


def chat_turns(request: Request) -> list[dict[str, str]]:
    """The user prompt and any rejected answers as chat messages (no system message)."""
    messages = [{"role": "user", "content": request.user}]
    for answer, reason in request.turns:
        messages.append({"role": "assistant", "content": answer or "(empty)"})
        messages.append({"role": "user", "content": retry_message(reason)})
    return messages


def redact(text: str, *secrets: str | None) -> str:
    """``text`` with every secret replaced, so no key reaches a log or a file."""
    for secret in secrets:
        if secret:
            text = text.replace(secret, "[redacted]")
    return text
