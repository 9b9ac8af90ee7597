"""write_report: a run, campaign or benchmark folder (see test_benchmark.py), and one-line
errors for the rest."""

from __future__ import annotations

from pathlib import Path

import pytest

from asildrive.replay.run import ReplayError
from asildrive.report import write_report


def _one_line(exc: pytest.ExceptionInfo) -> str:
    text = str(exc.value)
    assert "\n" not in text
    return text


def test_a_run_folder_gets_an_episode_report(run_copy) -> None:
    folder = run_copy("red")
    out = write_report(folder)
    assert out == folder / "report.html"
    assert "<h2>Rule triggers</h2>" in out.read_text()


def test_a_campaign_folder_gets_a_campaign_report(campaign_copy: Path, tmp_path: Path) -> None:
    out = write_report(campaign_copy, tmp_path / "c.html")
    assert out == tmp_path / "c.html"
    assert "<h2>Episodes</h2>" in out.read_text()


def test_missing_folder(tmp_path: Path) -> None:
    with pytest.raises(ReplayError) as exc:
        write_report(tmp_path / "nope")
    assert "no such run, campaign or benchmark folder" in _one_line(exc)


def test_not_a_run_folder(tmp_path: Path) -> None:
    (tmp_path / "notes.txt").write_text("hi")
    with pytest.raises(ReplayError) as exc:
        write_report(tmp_path)
    text = _one_line(exc)
    assert "not a run folder (no trace.jsonl)" in text
    assert "a campaign folder (no campaign.json) nor a benchmark folder (no benchmark.json)" in text


def test_empty_trace(tmp_path: Path) -> None:
    (tmp_path / "trace.jsonl").write_text("")
    with pytest.raises(ReplayError) as exc:
        write_report(tmp_path)
    assert "trace.jsonl: empty (no tick was recorded)" in _one_line(exc)


def test_broken_campaign_json(tmp_path: Path) -> None:
    (tmp_path / "campaign.json").write_text("{not json")
    with pytest.raises(ReplayError) as exc:
        write_report(tmp_path)
    assert "campaign.json:1: not a campaign file: not valid JSON" in _one_line(exc)
