"""Provider contracts against loopback servers speaking the real protocols.

OpenAI chat completions (``POST /chat/completions``, ``choices[0].message.content``) and the
Anthropic messages API (``POST /v1/messages``, ``x-api-key``, ``anthropic-version``,
``content[0].text``). Malformed, truncated, out-of-range and unknown-name answers are rejected,
retried a bounded number of times and never applied; a key never reaches the proposal file.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from asildrive.cli import app
from asildrive.refinement.errors import AnswerError, ProviderError
from asildrive.refinement.propose import propose
from asildrive.refinement.providers import make_provider
from asildrive.refinement.providers.anthropic_messages import AnthropicProvider
from asildrive.refinement.providers.openai_compat import OpenAIProvider

KEY = "sk-test-SECRET-0123456789"
WEIGHTS = {
    "lane_keeping": 0.7,
    "smoothness": 0.9,
    "curve_tracking": 1.1,
    "safety": 1.0,
    "progress": 0.4,
}
GOOD = json.dumps(
    {
        "worst_problem": "curve_tracking",
        "root_cause": "oscillation in bends",
        "reward_adjustments": WEIGHTS,
        "parameter_adjustments": {},
        "priority_fixes": ["Add a curve oscillation term."],
        "summary": "ok",
    }
)
BAD_ANSWERS = {
    "malformed": "{'worst_problem': curve",
    "out_of_range": GOOD.replace('"progress": 0.4', '"progress": 7.5'),
    "unknown_group": GOOD.replace('"smoothness"', '"comfort"'),
    "unknown_term": GOOD.replace(
        '"parameter_adjustments": {}', '"parameter_adjustments": {"warp_drive": {"k": 1}}'
    ),
}


def _openai(server: Any, key: str | None = KEY) -> OpenAIProvider:
    return OpenAIProvider("test-model", server.url + "/v1", key, timeout=5)


def test_openai_request_shape_and_answer(llm_server: Any, summary_file: Path) -> None:
    llm_server.responses.append((200, llm_server.openai_reply(GOOD)))
    path = propose(summary_file, _openai(llm_server))
    (request,) = llm_server.requests
    assert request["path"] == "/v1/chat/completions"
    assert request["headers"]["authorization"] == f"Bearer {KEY}"
    body = request["body"]
    assert body["model"] == "test-model" and body["response_format"] == {"type": "json_object"}
    assert [m["role"] for m in body["messages"]] == ["system", "user"]
    assert "You are evaluating SUMMARIZED curve steering episodes" in body["messages"][1]["content"]
    data = json.loads(path.read_text())
    assert data["status"] == "valid" and data["answer"]["reward_adjustments"] == WEIGHTS
    assert data["provider"] == "openai" and data["model"] == "test-model"
    assert KEY not in path.read_text()


@pytest.mark.parametrize("kind", sorted(BAD_ANSWERS))
def test_a_rejected_answer_is_retried_with_the_reason(
    llm_server: Any, summary_file: Path, kind: str
) -> None:
    llm_server.responses += [
        (200, llm_server.openai_reply(BAD_ANSWERS[kind])),
        (200, llm_server.openai_reply(GOOD)),
    ]
    data = json.loads(propose(summary_file, _openai(llm_server)).read_text())
    first, second = data["attempts"]
    assert "rejected" in first and first["raw"] == BAD_ANSWERS[kind]
    assert second["accepted"] and data["answer"]["reward_adjustments"] == WEIGHTS
    retry = llm_server.requests[1]["body"]["messages"]
    assert retry[-2] == {"role": "assistant", "content": BAD_ANSWERS[kind]}
    assert "Your answer was rejected" in retry[-1]["content"]


def test_bad_answers_every_time_are_never_applied(
    llm_server: Any, summary_file: Path, tmp_path: Path
) -> None:
    llm_server.responses += [(200, llm_server.openai_reply(a)) for a in BAD_ANSWERS.values()]
    out = tmp_path / "p.json"
    with pytest.raises(AnswerError, match="no valid answer from openai in 3 attempt"):
        propose(summary_file, _openai(llm_server), out=out)
    assert len(llm_server.requests) == 3  # bounded
    data = json.loads(out.read_text())
    assert data["status"] == "rejected" and data["answer"] is None
    assert [a["rejected"][:9] for a in data["attempts"]] == ["malformed", "weight pr", "unknown r"]
    result = CliRunner().invoke(app, ["refine", "review", str(out), "--approve"])
    assert result.exit_code == 2 and "rejected request" in result.output


def test_a_truncated_answer_is_rejected(llm_server: Any, summary_file: Path) -> None:
    llm_server.responses += [
        (200, llm_server.openai_reply(GOOD[:60], finish_reason="length")),
        (200, llm_server.openai_reply(GOOD)),
    ]
    data = json.loads(propose(summary_file, _openai(llm_server)).read_text())
    assert data["attempts"][0]["rejected"] == "truncated answer (finish_reason 'length')"
    assert data["attempts"][0]["raw"] == GOOD[:60]


def test_server_errors_are_retried_a_refused_key_is_not(
    llm_server: Any, summary_file: Path, tmp_path: Path
) -> None:
    llm_server.responses += [(503, {"error": "busy"}), (200, llm_server.openai_reply(GOOD))]
    data = json.loads(propose(summary_file, _openai(llm_server)).read_text())
    assert "HTTP 503" in data["attempts"][0]["rejected"]
    llm_server.responses += [(401, {"error": {"message": f"bad key {KEY}"}})]
    with pytest.raises(AnswerError, match="HTTP 401"):
        propose(summary_file, _openai(llm_server), out=tmp_path / "p.json")
    assert len(llm_server.requests) == 3  # 503, 200, then one 401 and no retry
    assert KEY not in (tmp_path / "p.json").read_text()


def test_a_server_without_json_mode(llm_server: Any, summary_file: Path) -> None:
    llm_server.responses += [
        (400, {"error": "response_format is not supported"}),
        (200, llm_server.openai_reply(GOOD)),
    ]
    data = json.loads(propose(summary_file, _openai(llm_server)).read_text())
    assert data["status"] == "valid" and len(data["attempts"]) == 1
    assert "response_format" in llm_server.requests[0]["body"]
    assert "response_format" not in llm_server.requests[1]["body"]


def test_a_slow_server_times_out(llm_server: Any, summary_file: Path, tmp_path: Path) -> None:
    llm_server.responses += [(200, llm_server.openai_reply(GOOD), 1.5)] * 2
    slow = OpenAIProvider("m", llm_server.url, None, timeout=0.3)
    with pytest.raises(AnswerError, match=r"timed out after 0\.3 s"):
        propose(summary_file, slow, out=tmp_path / "p.json", attempts=2)


@pytest.mark.parametrize(
    "payload", [b"<html>no</html>", {"choices": []}, {"choices": [{"message": {}}]}]
)
def test_unexpected_response_shapes_are_errors(
    llm_server: Any, summary_file: Path, tmp_path: Path, payload: Any
) -> None:
    llm_server.responses += [(200, payload)] * 3
    with pytest.raises(AnswerError, match="no valid answer"):
        propose(summary_file, _openai(llm_server), out=tmp_path / "p.json")


def test_openai_compatible_by_base_url_from_the_environment(
    llm_server: Any, summary_file: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("OPENAI_BASE_URL", llm_server.url + "/v1")  # a local server, no key
    llm_server.responses.append((200, llm_server.openai_reply(GOOD)))
    result = CliRunner().invoke(app, ["refine", "propose", str(summary_file), "--model", "llama3"])
    assert result.exit_code == 0, result.output
    request = llm_server.requests[0]
    assert request["body"]["model"] == "llama3" and "authorization" not in request["headers"]


def test_the_key_never_reaches_the_proposal_or_the_output(
    llm_server: Any, summary_file: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("OPENAI_API_KEY", KEY)
    echo = GOOD.replace("oscillation in bends", f"you sent {KEY}")
    llm_server.responses.append((200, llm_server.openai_reply(echo)))
    result = CliRunner().invoke(
        app, ["refine", "propose", str(summary_file), "--base-url", llm_server.url]
    )
    assert result.exit_code == 0, result.output
    assert llm_server.requests[0]["headers"]["authorization"] == f"Bearer {KEY}"
    assert KEY not in result.output
    assert KEY not in (summary_file.parent / "proposal.json").read_text()


def test_anthropic_messages_protocol(
    llm_server: Any, summary_file: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("ANTHROPIC_API_KEY", KEY)
    monkeypatch.setenv("ANTHROPIC_BASE_URL", llm_server.url)
    llm_server.responses += [
        (200, llm_server.anthropic_reply(BAD_ANSWERS["out_of_range"])),
        (200, llm_server.anthropic_reply(GOOD[:80], stop_reason="max_tokens")),
        (200, llm_server.anthropic_reply(GOOD)),
    ]
    provider = make_provider(None, model="claude-test")
    assert isinstance(provider, AnthropicProvider)
    data = json.loads(propose(summary_file, provider).read_text())
    request = llm_server.requests[0]
    assert request["path"] == "/v1/messages"
    assert request["headers"]["x-api-key"] == KEY
    assert request["headers"]["anthropic-version"] == "2023-06-01"
    body = request["body"]
    assert body["model"] == "claude-test" and body["max_tokens"] > 0
    assert body["system"] and body["messages"][0]["role"] == "user"
    assert "out of range" in data["attempts"][0]["rejected"]
    assert "truncated" in data["attempts"][1]["rejected"]
    assert data["answer"]["reward_adjustments"] == WEIGHTS
    assert data["provider"] == "anthropic" and data["model"] == "claude-test"
    assert KEY not in json.dumps(data)


def test_missing_keys_are_one_line_errors() -> None:
    with pytest.raises(ProviderError, match="OPENAI_API_KEY"):
        make_provider("openai", env={})
    with pytest.raises(ProviderError, match="ANTHROPIC_API_KEY"):
        make_provider("anthropic", env={})


def test_the_default_provider_follows_the_keys() -> None:
    from asildrive.refinement.providers import default_provider

    assert default_provider({}) == "offline"
    assert default_provider({"OPENAI_API_KEY": "x"}) == "openai"
    assert default_provider({"ANTHROPIC_API_KEY": "x"}) == "anthropic"
