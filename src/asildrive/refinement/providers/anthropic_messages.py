"""Anthropic's messages API: ``POST {base}/v1/messages`` with ``x-api-key``.

The key comes from ``ANTHROPIC_API_KEY`` (``ANTHROPIC_BASE_URL`` moves the endpoint, e.g. to a
proxy); the answer is the text blocks of ``content``; ``stop_reason: max_tokens`` is a
truncated answer.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from asildrive.refinement.errors import AnswerError, ProviderError
from asildrive.refinement.providers.base import Answer, Request, chat_turns, redact
from asildrive.refinement.providers.http import post_json

DEFAULT_BASE_URL = "https://api.anthropic.com"
DEFAULT_MODEL = "claude-sonnet-4-5"
API_VERSION = "2023-06-01"
MAX_TOKENS = 4096


class AnthropicProvider:
    name = "anthropic"

    def __init__(
        self,
        api_key: str,
        model: str = DEFAULT_MODEL,
        base_url: str = DEFAULT_BASE_URL,
        timeout: float = 120.0,
    ) -> None:
        self.model, self.base_url = model, base_url.rstrip("/")
        self._key, self.timeout = api_key, timeout

    @classmethod
    def from_env(
        cls, model: str | None, base_url: str | None, timeout: float, env: Mapping[str, str]
    ) -> AnthropicProvider:
        key = env.get("ANTHROPIC_API_KEY")
        if not key:
            raise ProviderError("provider anthropic needs ANTHROPIC_API_KEY", retryable=False)
        url = base_url or env.get("ANTHROPIC_BASE_URL") or DEFAULT_BASE_URL
        return cls(key, model or env.get("ANTHROPIC_MODEL") or DEFAULT_MODEL, url, timeout)

    def complete(self, request: Request) -> Answer:
        body = {
            "model": self.model,
            "max_tokens": MAX_TOKENS,
            "system": request.system,
            "messages": chat_turns(request),
        }
        headers = {"x-api-key": self._key, "anthropic-version": API_VERSION}
        data = post_json(f"{self.base_url}/v1/messages", body, headers, self.timeout, self._key)
        return Answer(_text(data, self._key), str(data.get("model") or self.model))


def _text(data: Mapping[str, Any], key: str | None) -> str:
    blocks = data.get("content")
    if not isinstance(blocks, list):
        raise ProviderError("unexpected response: no content blocks")
    text = "".join(
        b.get("text", "") for b in blocks if isinstance(b, Mapping) and b.get("type") == "text"
    )
    if not text.strip():
        raise AnswerError("empty answer (no text block)")
    if data.get("stop_reason") == "max_tokens":
        raise AnswerError("truncated answer (stop_reason 'max_tokens')", redact(text, key))
    return redact(text, key)
