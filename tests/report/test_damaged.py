"""``asildrive report`` on damaged campaign and benchmark folders (issue 15, "Fail safe"): one
line ``error: <file>:<line>: <what>``, exit code 2, nothing changed; a cut episode trace is
reported with a notice."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from asildrive.cli import app

RUNNER = CliRunner()


def _report(folder: Path):
    result = RUNNER.invoke(app, ["report", str(folder)])
    assert "Traceback" not in result.output
    return result


def _error(folder: Path) -> str:
    result = _report(folder)
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), result.output
    assert not (folder / "report.html").exists()
    return lines[0]


def _half(path: Path) -> int:
    """Cut ``path`` in half; the line the JSON then ends on."""
    data = path.read_bytes()[: path.stat().st_size // 2]
    path.write_bytes(data)
    return data.count(b"\n") + 1


def test_a_cut_campaign_json(campaign_copy: Path) -> None:
    path = campaign_copy / "campaign.json"
    line = _half(path)
    before = path.read_bytes()
    assert _error(campaign_copy) == (
        f"error: {path}:{line}: not a campaign file: cut short (the JSON ends unfinished)"
    )
    assert path.read_bytes() == before


@pytest.mark.parametrize(
    ("doc", "message"),
    [
        ([], "not a campaign file (a list, expected an object)"),
        ({}, "not a campaign file (no 'episodes' list)"),
        ({"episodes": [{"seed": 1}, 7]}, "not a campaign file (episodes 1 is not an object)"),
    ],
)
def test_a_campaign_json_of_the_wrong_shape(campaign_copy: Path, doc, message: str) -> None:
    path = campaign_copy / "campaign.json"
    path.write_text(json.dumps(doc))
    assert _error(campaign_copy) == f"error: {path}: {message}"


def test_a_damaged_episode_summary_of_a_campaign(campaign_copy: Path) -> None:
    path = campaign_copy / "ep001_seed2" / "summary.json"
    path.write_bytes(bytes(range(128, 256)))
    assert _error(campaign_copy) == (
        f"error: {path}:1: not an episode summary: not UTF-8 text (byte 0)"
    )


def test_a_cut_episode_trace_of_a_campaign_is_reported_with_a_notice(campaign_copy: Path) -> None:
    trace = campaign_copy / "ep002_seed2" / "trace.jsonl"
    lines = trace.read_bytes().splitlines(keepends=True)
    trace.write_bytes(b"".join(lines[:-1]) + lines[-1][:100])
    result = _report(campaign_copy)
    assert result.exit_code == 0, result.output
    notice = f"{trace}:{len(lines)}: truncated after tick {len(lines) - 2}"
    assert f"warning: {notice}" in result.output
    assert notice in (trace.parent / "report.html").read_text()


def test_a_missing_episode_folder_is_a_note(campaign_copy: Path) -> None:
    shutil.rmtree(campaign_copy / "ep001_seed2")
    result = _report(campaign_copy)
    assert result.exit_code == 0, result.output
    assert "run folder missing" in (campaign_copy / "report.html").read_text()


def test_a_campaign_that_did_not_finish(campaign_copy: Path) -> None:
    (campaign_copy / "campaign.json").unlink()
    (campaign_copy / "jobs.json").write_text('{"net": null, "episodes": []}')
    assert _error(campaign_copy) == (
        f"error: {campaign_copy} is a campaign or benchmark that did not finish (jobs.json, but "
        "no campaign.json nor benchmark.json): rerun the same command to resume it, or give one "
        "of its episode folders"
    )


def test_a_cut_benchmark_json(benchmark_copy: Path) -> None:
    path = benchmark_copy / "benchmark.json"
    line = _half(path)
    assert _error(benchmark_copy) == (
        f"error: {path}:{line}: not a benchmark file: cut short (the JSON ends unfinished)"
    )


def test_a_damaged_worst_trace_is_a_note_and_a_warning(benchmark_copy: Path) -> None:
    doc = json.loads((benchmark_copy / "benchmark.json").read_text())
    name, rel = next(iter(doc["worst"].items()))
    trace = benchmark_copy / rel / "trace.jsonl"
    lines = trace.read_bytes().splitlines(keepends=True)
    lines[3] = b"{oops\n"
    trace.write_bytes(b"".join(lines))
    result = _report(benchmark_copy)
    assert result.exit_code == 0, result.output
    assert f"warning: {trace}:4: not a trace line: not valid JSON (" in result.output
    assert f"the worst episode of {name} is left out of the report" in result.output
    assert f"worst episode of {name}: {trace}:4" in (benchmark_copy / "report.html").read_text()
