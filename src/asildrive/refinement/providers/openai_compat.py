"""Any OpenAI-compatible chat-completions endpoint: OpenAI, a local Ollama, vLLM, llama.cpp.

``POST {base_url}/chat/completions`` with the system and user messages and, by default,
``response_format: {"type": "json_object"}`` (dropped if the server refuses it with 400); the
answer is ``choices[0].message.content``. The key comes from ``OPENAI_API_KEY`` and the endpoint
from ``OPENAI_BASE_URL`` (default ``https://api.openai.com/v1``); a local server needs no key.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from asildrive.refinement.errors import AnswerError, ProviderError
from asildrive.refinement.providers.base import Answer, Request, chat_turns, redact
from asildrive.refinement.providers.http import post_json

DEFAULT_BASE_URL = "https://api.openai.com/v1"
DEFAULT_MODEL = "gpt-5.2"  # the paper's critic


class OpenAIProvider:
    name = "openai"

    def __init__(
        self,
        model: str = DEFAULT_MODEL,
        base_url: str = DEFAULT_BASE_URL,
        api_key: str | None = None,
        timeout: float = 120.0,
        json_mode: bool = True,
    ) -> None:
        self.model, self.base_url = model, base_url.rstrip("/")
        self._key, self.timeout, self.json_mode = api_key, timeout, json_mode

    @classmethod
    def from_env(
        cls, model: str | None, base_url: str | None, timeout: float, env: Mapping[str, str]
    ) -> OpenAIProvider:
        """Key and endpoint from the environment; the official endpoint needs a key."""
        url = base_url or env.get("OPENAI_BASE_URL") or DEFAULT_BASE_URL
        key = env.get("OPENAI_API_KEY") or None
        if key is None and url.rstrip("/") == DEFAULT_BASE_URL:
            raise ProviderError(
                "provider openai needs OPENAI_API_KEY (or OPENAI_BASE_URL for a local server)",
                retryable=False,
            )
        return cls(model or env.get("OPENAI_MODEL") or DEFAULT_MODEL, url, key, timeout)

    def complete(self, request: Request) -> Answer:
        try:
            data = self._post(request)
        except ProviderError as exc:
            if not (self.json_mode and exc.status in (400, 422)):
                raise
            self.json_mode = False  # a server without JSON mode: ask again without it
            data = self._post(request)
        return Answer(_content(data, self._key), str(data.get("model") or self.model))

    def _post(self, request: Request) -> dict[str, Any]:
        body: dict[str, Any] = {
            "model": self.model,
            "messages": [{"role": "system", "content": request.system}, *chat_turns(request)],
        }
        if self.json_mode:
            body["response_format"] = {"type": "json_object"}
        headers = {"authorization": f"Bearer {self._key}"} if self._key else {}
        url = f"{self.base_url}/chat/completions"
        return post_json(url, body, headers, self.timeout, self._key)


def _content(data: Mapping[str, Any], key: str | None) -> str:
    try:
        choice = data["choices"][0]
        content = choice["message"]["content"]
    except (KeyError, IndexError, TypeError):
        raise ProviderError("unexpected response: no choices[0].message.content") from None
    if not isinstance(content, str) or not content.strip():
        raise AnswerError("empty answer (no message content)")
    if choice.get("finish_reason") == "length":
        raise AnswerError("truncated answer (finish_reason 'length')", redact(content, key))
    return redact(content, key)
