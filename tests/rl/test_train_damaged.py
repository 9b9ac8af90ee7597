"""Resuming a damaged train folder (issue 15, "Fail safe"): one line naming the file (and the
line), exit code 2, nothing in the folder changed; ``refine summarize`` of one likewise."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from asildrive.cli import app
from asildrive.rl.train import TrainError, _done_rows, _load_model

RUNNER = CliRunner()
CSV = (
    "# command: asildrive train --controller curve --reward v0 --episodes 2\n"
    "# commit: abc\n# seed: 0\n"
    "episode,seed,outcome,steps,steering_oscillations,steering_smoothness,"
    "curve_steering_oscillations,curve_steps,curve_oscillation_rate,avg_lane_error,progress_m,"
    "return\n"
    "0,0,completed,10,2,0.1,0,0,0.0,0.2,1.3,1.37\n"
    "1,1,completed,10,0,0.1,0,0,0.0,0.5,0.1,0.15\n"
)


def _fails(*args: str) -> str:
    result = RUNNER.invoke(app, list(args))
    assert "Traceback" not in result.output
    assert result.exit_code == 2, result.output
    lines = [ln for ln in result.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: "), result.output
    return lines[0]


def test_a_cut_last_row_is_refused_not_appended_to(tmp_path: Path) -> None:
    path = tmp_path / "episodes.csv"
    path.write_text(CSV[:-10])
    with pytest.raises(TrainError) as exc:
        _done_rows(path)
    assert str(exc.value).startswith(f"{path}:6: the last row is cut")
    line = _fails(
        "train", "--controller", "curve", "--episodes", "3", "--steps", "10", "--out", str(tmp_path)
    )
    assert line.startswith(f"error: {path}:6: the last row is cut")
    assert path.read_text() == CSV[:-10] and sorted(p.name for p in tmp_path.iterdir()) == [
        "episodes.csv"
    ]


def test_complete_rows_are_counted(tmp_path: Path) -> None:
    path = tmp_path / "episodes.csv"
    path.write_text(CSV)
    assert _done_rows(path) == 2


def test_a_binary_csv_names_the_file(tmp_path: Path) -> None:
    path = tmp_path / "episodes.csv"
    path.write_bytes(b"episode\n\xff\xfe")
    with pytest.raises(TrainError, match=r"episodes\.csv:2: not UTF-8 text \(byte 8"):
        _done_rows(path)


def test_a_damaged_model_is_one_line(tmp_path: Path) -> None:
    path = tmp_path / "model.zip"
    path.write_bytes(b"PK\x03\x04 not really a zip")
    with pytest.raises(TrainError) as exc:
        _load_model(path, None)
    assert str(exc.value).startswith(f"{path}: not a PPO model that can be resumed (")
    assert path.read_bytes() == b"PK\x03\x04 not really a zip"


def test_refine_summarize_of_a_damaged_train_folder(tmp_path: Path) -> None:
    (tmp_path / "episodes.csv").write_text(CSV)
    info = tmp_path / "train.json"
    info.write_text('{"controller": "curve",')
    assert _fails("refine", "summarize", str(tmp_path)) == (
        f"error: {info}:1: not a train folder's train.json: cut short (the JSON ends unfinished)"
    )
    info.unlink()
    (tmp_path / "episodes.csv").write_text(CSV[:-10])  # a stopped run: its complete rows count
    result = RUNNER.invoke(app, ["refine", "summarize", str(tmp_path)])
    assert result.exit_code == 0, result.output
    assert '"episodes": 1' in (tmp_path / "summary.json").read_text()
