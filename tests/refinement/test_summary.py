"""refine summarize on the committed experiment's CSVs and on bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from asildrive.cli import app
from asildrive.refinement.summary import SummaryError, summarize

ROOT = Path(__file__).resolve().parents[2]
V0 = ROOT / "results" / "curve_rewards" / "v0"


def _write(folder: Path, rows: list[str]) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    header = (
        "episode,seed,outcome,steps,steering_oscillations,steering_smoothness,"
        "curve_steering_oscillations,curve_steps,curve_oscillation_rate,avg_lane_error,"
        "progress_m,return"
    )
    (folder / "episodes.csv").write_text("# command: test\n" + header + "\n" + "\n".join(rows))
    return folder


def test_summary_by_hand(tmp_path: Path) -> None:
    folder = _write(
        tmp_path / "t",
        [
            "0,0,off_road,10,4,0.2,2,5,0.4,0.3,5.0,-1",
            "1,1,completed,600,10,0.1,0,50,0.0,0.1,100.0,3",
        ],
    )
    s = summarize(folder, last=200)
    assert s["episodes"] == 2 and s["outcomes"] == {"off_road": 1, "completed": 1}
    assert s["steering_oscillations"]["mean"] == 7.0
    assert s["avg_lane_error"]["median"] == pytest.approx(0.2)
    assert summarize(folder, last=1)["outcomes"] == {"completed": 1}


@pytest.mark.skipif(not V0.exists(), reason="the committed experiment is not here")
def test_summary_of_the_committed_v0(tmp_path: Path) -> None:
    result = CliRunner().invoke(
        app, ["refine", "summarize", str(V0), "--out", str(tmp_path / "s.json")]
    )
    assert result.exit_code == 0, result.output
    data = json.loads((tmp_path / "s.json").read_text())
    assert data["reward_version"] == "v0" and data["episodes"] == 200
    assert sum(data["outcomes"].values()) == 200


@pytest.mark.parametrize("setup", ["missing", "no_csv", "bad_column"])
def test_bad_train_folders_are_one_line_errors(tmp_path: Path, setup: str) -> None:
    folder = tmp_path / "t"
    if setup == "no_csv":
        folder.mkdir()
    if setup == "bad_column":
        _write(folder, ["0,0,off_road,10,x,0.2,2,5,0.4,0.3,5.0,-1"])
    with pytest.raises(SummaryError):
        summarize(folder)
    result = CliRunner().invoke(app, ["refine", "summarize", str(folder)])
    assert result.exit_code == 2 and "Traceback" not in result.output
