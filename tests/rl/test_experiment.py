"""The curve-reward experiment on a tiny budget: trains, plots, tabulates, re-plots from CSVs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from typer.testing import CliRunner

from asildrive.cli import app
from asildrive.evaluation.batch import Where
from asildrive.rl.experiment import (
    iqm,
    run_curve_rewards,
    seed_interval,
    trailing_median,
    weighted_oscillation,
)
from asildrive.rl.heldout import HELD_OUT_SEED, WORLD_STRIDE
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
    # the first run's one-seed layout reads as one seed; ours beside the paper's V3 figure
    assert "| V0 | 1 | 3 |" in table and "/ 0.0627" in table and "/ 193.5" in table


def test_plot_only_needs_the_folder(tmp_path: Path) -> None:
    result = CliRunner().invoke(
        app, ["experiment", "curve-rewards", "--out", str(tmp_path / "nope"), "--plot-only"]
    )
    assert result.exit_code == 2 and "no such results folder" in result.output


def test_iqm_and_the_interval_across_seeds() -> None:
    assert iqm(np.array([1.0, 2.0, 3.0, 100.0])) == 2.5  # the middle half: 2 and 3
    assert iqm(np.array([4.0])) == 4.0
    st = seed_interval([1.0, 2.0, 3.0, 4.0, 100.0])
    assert st["iqm"] == 3.0 and st["median"] == 3.0 and st["seeds"] == 5
    assert st["ci95"][0] <= 3.0 <= st["ci95"][1]
    assert seed_interval([])["iqm"] is None


def test_seeds_pair_worlds_and_drive_the_held_out_ones(tmp_path: Path) -> None:
    run_curve_rewards(
        tmp_path, 2, versions=("v0", "v3"), seeds=2, held_out=2, steps=60, where=Where(workers=2)
    )
    for version in ("v0", "v3"):
        for k in (0, 1):
            folder = tmp_path / version / f"seed{k}"
            rows = [
                ln.split(",")
                for ln in (folder / "episodes.csv").read_text().splitlines()
                if ln[:1].isdigit()
            ]
            assert int(rows[0][1]) >= k * WORLD_STRIDE  # seed k's own worlds
            held = (folder / "heldout.csv").read_text().splitlines()
            assert held[0].startswith(f"# held-out worlds from seed {HELD_OUT_SEED}")
            assert len([ln for ln in held if ln[:1].isdigit()]) == 2
    # episode n of every version on seed k drives the same world
    first = {
        v: (tmp_path / v / "seed1" / "episodes.csv").read_text().splitlines()[4].split(",")[1]
        for v in ("v0", "v3")
    }
    assert first["v0"] == first["v3"]
    table = (tmp_path / "table.md").read_text()
    assert "| V3 | 2 | 2 |" in table and "Held-out worlds" in table
    # the same command again resumes: nothing is trained or driven twice
    stamps = {p: p.stat().st_mtime_ns for p in tmp_path.rglob("heldout.csv")}
    rows = {p: p.read_text() for p in tmp_path.rglob("episodes.csv")}
    run_curve_rewards(
        tmp_path, 2, versions=("v0", "v3"), seeds=2, held_out=2, steps=60, where=Where(workers=2)
    )
    assert {p: p.stat().st_mtime_ns for p in tmp_path.rglob("heldout.csv")} == stamps
    assert {p: p.read_text() for p in tmp_path.rglob("episodes.csv")} == rows


def test_an_ordering_is_judged_on_paired_seeds() -> None:
    from asildrive.rl.experiment import paired_difference

    lower = paired_difference([0.05, 0.06, 0.04, 0.05, 0.06], [0.08, 0.09, 0.07, 0.08, 0.10])
    assert lower["ci95"][1] < 0  # every seed lower: the interval is below 0
    mixed = paired_difference([0.05, 0.09, 0.04, 0.10, 0.06], [0.08, 0.06, 0.07, 0.07, 0.08])
    assert mixed["ci95"][0] < 0 < mixed["ci95"][1]
    assert paired_difference([1.0], [2.0])["ci95"] is None  # one seed: no interval


def test_the_experiment_s_exploration_default_is_the_chosen_one() -> None:
    import inspect

    from asildrive.cli.experiment import experiment_curve_rewards
    from asildrive.rl.experiment import EXPLORATION_LOG_STD, TrainJob

    default = inspect.signature(experiment_curve_rewards).parameters["log_std_init"].default
    assert default == EXPLORATION_LOG_STD == TrainJob("v0", 0, 1, Path("x"), 10).log_std_init
