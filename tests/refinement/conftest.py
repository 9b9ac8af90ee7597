"""Shared fixtures: a clean LLM environment, no retry pauses, a loopback chat server."""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Iterator
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any

import pytest

LLM_ENV = (
    "OPENAI_API_KEY",
    "OPENAI_BASE_URL",
    "OPENAI_MODEL",
    "ANTHROPIC_API_KEY",
    "ANTHROPIC_BASE_URL",
    "ANTHROPIC_MODEL",
    "ASILDRIVE_REWARD_VERSIONS",
)


@pytest.fixture(autouse=True)
def _no_llm_env(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in LLM_ENV:
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setattr("asildrive.refinement.ask.BACKOFF_S", 0.0)


class LoopbackServer:
    """A ThreadingHTTPServer on 127.0.0.1:0 that answers queued responses in order.

    Each response is ``(status, body)``, body a dict (sent as JSON) or bytes, optionally with a
    third item: seconds to wait before answering. Every request is recorded.
    """

    def __init__(self) -> None:
        self.responses: list[tuple[Any, ...]] = []
        self.requests: list[dict[str, Any]] = []
        server = self

        class Handler(BaseHTTPRequestHandler):
            def do_POST(self) -> None:
                length = int(self.headers.get("content-length", 0))
                body = json.loads(self.rfile.read(length) or b"{}")
                server.requests.append(
                    {
                        "path": self.path,
                        "headers": {k.lower(): v for k, v in self.headers.items()},
                        "body": body,
                    }
                )
                status, payload, *delay = server.responses.pop(0)
                if delay:
                    time.sleep(delay[0])
                data = payload if isinstance(payload, bytes) else json.dumps(payload).encode()
                try:
                    self.send_response(status)
                    self.send_header("content-type", "application/json")
                    self.send_header("content-length", str(len(data)))
                    self.end_headers()
                    self.wfile.write(data)
                except (BrokenPipeError, ConnectionResetError):
                    pass

            def log_message(self, *args: Any) -> None:
                pass

        self.httpd = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.httpd.daemon_threads = True
        self.httpd.block_on_close = False
        self.thread = threading.Thread(
            target=self.httpd.serve_forever, kwargs={"poll_interval": 0.02}, daemon=True
        )

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.httpd.server_address[1]}"

    @staticmethod
    def openai_reply(content: str, finish_reason: str = "stop") -> dict[str, Any]:
        """The chat-completions response shape."""
        return {
            "id": "chatcmpl-1",
            "object": "chat.completion",
            "model": "test-model",
            "choices": [
                {
                    "index": 0,
                    "message": {"role": "assistant", "content": content},
                    "finish_reason": finish_reason,
                }
            ],
        }

    @staticmethod
    def anthropic_reply(text: str, stop_reason: str = "end_turn") -> dict[str, Any]:
        """The messages-API response shape."""
        return {
            "id": "msg_1",
            "type": "message",
            "role": "assistant",
            "model": "claude-test",
            "content": [{"type": "text", "text": text}],
            "stop_reason": stop_reason,
        }


@pytest.fixture
def llm_server() -> Iterator[LoopbackServer]:
    server = LoopbackServer()
    server.thread.start()
    yield server
    server.httpd.shutdown()
    server.httpd.server_close()


EPISODES_HEADER = (
    "episode,seed,outcome,steps,steering_oscillations,steering_smoothness,"
    "curve_steering_oscillations,curve_steps,curve_oscillation_rate,avg_lane_error,"
    "progress_m,return"
)


@pytest.fixture
def summary_file(tmp_path: Path) -> Path:
    """A summary of a tiny fake V0 train folder (no training): ``TMP/train/summary.json``."""
    from asildrive.refinement.summary import write_summary

    folder = tmp_path / "train"
    folder.mkdir()
    rows = [
        "0,0,off_road,40,12,0.21,8,30,0.27,0.42,12.0,-9.5",
        "1,1,good_progress,600,30,0.08,10,120,0.08,0.18,140.0,55.1",
        "2,2,collision,90,9,0.15,2,20,0.1,0.3,25.0,-12.0",
    ]
    (folder / "episodes.csv").write_text(
        "# command: test\n" + EPISODES_HEADER + "\n" + "\n".join(rows)
    )
    (folder / "train.json").write_text(json.dumps({"controller": "curve", "reward": "v0"}))
    return write_summary(folder)
