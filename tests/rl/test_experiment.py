"""The curve-reward experiment on a tiny budget: trains, plots, tabulates, re-plots from CSVs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from typer.testing import CliRunner

from asildrive.cli import app
from asildrive.rl.experiment import trailing_median, weighted_oscillation
from asildrive.rl.train import PPOConfig, train

TINY = PPOConfig(net_arch=(8, 8), n_steps=128, batch_size=64, n_epochs=1)


def test_trailing_median_and_weighted_rate() -> None:
    assert list(trailing_median(np.array([1.0, 3.0, 2.0, 10.0]), window=2)) == [1.0, 2.0, 2.5, 6.0]
    data = {"curve_steps": np.array([10.0, 30.0]), "curve_oscillation_rate": np.array([0.5, 0.1])}
    assert weighted_oscillation(data) == (5.0 + 3.0) / 40.0


def test_plots_and_table_from_csvs(tmp_path: Path) -> None:
    for version in ("v0", "v3"):
        train(
            "curve",
            version,
            episodes=3,
            out_dir=tmp_path / version,
            steps_per_episode=40,
            config=TINY,
        )
    result = CliRunner().invoke(
        app,
        [
            "experiment",
            "curve-rewards",
            "--out",
            str(tmp_path),
            "--versions",
            "v0,v3",
            "--plot-only",
        ],
    )
    assert result.exit_code == 0, result.output
    for name in ("learning_dynamics.png", "final_200.png", "table.md"):
        assert (tmp_path / name).stat().st_size > 0
    table = (tmp_path / "table.md").read_text()
    assert "| V0 | 3 |" in table and "/ 0.0627" in table  # ours beside the paper's V3 figure


def test_plot_only_needs_the_folder(tmp_path: Path) -> None:
    result = CliRunner().invoke(
        app, ["experiment", "curve-rewards", "--out", str(tmp_path / "nope"), "--plot-only"]
    )
    assert result.exit_code == 2 and "no such results folder" in result.output
