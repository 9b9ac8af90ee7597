"""Bad input to the refinement commands: one line, exit code 2, never a traceback."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from asildrive.cli import app

RUNNER = CliRunner()


def _fails(*args: str) -> str:
    result = RUNNER.invoke(app, list(args))
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    lines = [ln for ln in result.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: "), result.output
    return lines[0]


def test_unknown_provider_lists_the_choices(tmp_path: Path) -> None:
    line = _fails("refine", "propose", str(tmp_path / "missing.json"), "--provider", "nope")
    assert "unknown provider 'nope' (choose from: offline, replay, openai, anthropic)" in line


@pytest.mark.parametrize(
    ("content", "reason"),
    [
        (None, "no such summary"),
        ("{not json", "malformed JSON"),
        ('{"schema": "other"}', "is not a summary"),
        ("[1]", "is a JSON object"),
    ],
)
def test_bad_summaries(tmp_path: Path, content: str | None, reason: str) -> None:
    path = tmp_path / "s.json"
    if content is not None:
        path.write_text(content)
    assert reason in _fails("refine", "propose", str(path), "--provider", "replay")


def test_openai_without_a_key(summary_file: Path) -> None:
    assert "OPENAI_API_KEY" in _fails(
        "refine", "propose", str(summary_file), "--provider", "openai"
    )


def test_unknown_reward_version(summary_file: Path) -> None:
    line = _fails("refine", "propose", str(summary_file), "--provider", "replay", "--reward", "v9")
    assert "unknown reward version 'v9'" in line


def test_bad_proposals(tmp_path: Path, summary_file: Path) -> None:
    assert "no such proposal" in _fails("refine", "review", str(tmp_path / "m.json"), "--reject")
    assert "is not a proposal" in _fails("refine", "review", str(summary_file), "--approve")
    proposal = tmp_path / "p.json"
    RUNNER.invoke(app, ["refine", "propose", str(summary_file), "--out", str(proposal)])
    line = _fails("refine", "review", str(proposal), "--approve", "--reject")
    assert "not both" in line
    assert "not KEY=NUMBER" in _fails("refine", "review", str(proposal), "--set", "x", "--approve")


def test_bad_loop_and_train_requests(tmp_path: Path) -> None:
    assert "no such train folder" in _fails("refine", "loop", str(tmp_path / "none"))
    line = _fails(
        "train", "--controller", "curve", "--reward", "v0.r7", "--out", str(tmp_path / "t")
    )
    assert "unknown reward version 'v0.r7'" in line
