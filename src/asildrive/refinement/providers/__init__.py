"""LLM providers for the offline loop (never imported by the runtime).

``offline`` (a deterministic analyzer, not an LLM), ``replay`` (recorded answers), ``openai``
(any OpenAI-compatible chat-completions endpoint) and ``anthropic`` (the messages API). HTTP is
the standard library's; keys come from the environment and never reach a file or a log.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

from asildrive.refinement.errors import RefineError
from asildrive.refinement.providers.base import Answer, Provider, Request

PROVIDERS = ("offline", "replay", "openai", "anthropic")

__all__ = ["PROVIDERS", "Answer", "Provider", "Request", "default_provider", "make_provider"]


def default_provider(env: Mapping[str, str] | None = None) -> str:
    """``openai`` or ``anthropic`` when its key (or a local endpoint) is set, else ``offline``."""
    env = os.environ if env is None else env
    if env.get("OPENAI_API_KEY") or env.get("OPENAI_BASE_URL"):
        return "openai"
    if env.get("ANTHROPIC_API_KEY"):
        return "anthropic"
    return "offline"


def check_provider(name: str) -> str:
    if name not in PROVIDERS:
        raise RefineError(f"unknown provider {name!r} (choose from: {', '.join(PROVIDERS)})")
    return name


def make_provider(
    name: str | None,
    *,
    model: str | None = None,
    base_url: str | None = None,
    recording: Path | None = None,
    timeout: float = 120.0,
    env: Mapping[str, str] | None = None,
) -> Provider:
    """The provider ``name`` (default: :func:`default_provider`)."""
    env = os.environ if env is None else env
    name = check_provider(name or default_provider(env))
    if name == "offline":
        from asildrive.refinement.providers.offline import OfflineAnalyzer

        return OfflineAnalyzer()
    if name == "replay":
        from asildrive.refinement.providers.replay import ReplayProvider

        return ReplayProvider(recording)
    if name == "openai":
        from asildrive.refinement.providers.openai_compat import OpenAIProvider

        return OpenAIProvider.from_env(model, base_url, timeout, env)
    from asildrive.refinement.providers.anthropic_messages import AnthropicProvider

    return AnthropicProvider.from_env(model, base_url, timeout, env)
