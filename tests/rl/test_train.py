"""Smoke training per controller (a few thousand steps): saves, reloads, drives, resumes."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import pytest

from asildrive.drivers import StackConfig, StackDriver
from asildrive.episode import run_episode
from asildrive.rl.train import PPOConfig, TrainError, train
from asildrive.world.scenario import load_scenario

TINY = PPOConfig(net_arch=(16, 16), n_steps=256, batch_size=64, n_epochs=2)


@pytest.mark.parametrize("controller", ["curve", "speed"])
def test_smoke_training_saves_reloads_and_drives(tmp_path: Path, controller: str) -> None:
    out = tmp_path / "policies" / controller
    # curve: the policy's transitions only (PID's straights inside its steps), so more episodes
    # for one PPO update (256 steps)
    episodes = 12 if controller == "curve" else 6
    figures = train(
        controller, "v3", episodes=episodes, out_dir=out, steps_per_episode=120, config=TINY
    )
    assert figures["episodes"] >= episodes and figures["timesteps"] >= 256
    assert (out / "model.zip").exists() and (out / "policy.npz").exists()
    lines = (out / "episodes.csv").read_text().splitlines()
    assert lines[0].startswith("# command: asildrive train --controller")
    assert lines[3].startswith("episode,seed,outcome")
    assert json.loads((out / "train.json").read_text())["controller"] == controller
    from asildrive.world.factory import make_world

    strategy = "curve" if controller == "curve" else "speed"
    summary = run_episode(
        make_world(),
        StackDriver(StackConfig(strategy=strategy, policies=tmp_path / "policies")),
        None,
        load_scenario("heavy_rain", 1),
        1,
        steps=80,
        out_dir=tmp_path / "drive",
    ).summary
    assert summary["steps"] > 0
    first = json.loads((tmp_path / "drive" / "trace.jsonl").read_text().splitlines()[0])
    assert first["command"]["source"] == strategy
    assert not any("fallback" in n for n in first["command"]["notes"])


def test_episodes_csv_logs_the_exploration(tmp_path: Path) -> None:
    # fewer steps than one rollout: no update yet, the std is the declared initial one
    config = PPOConfig(net_arch=(16, 16), n_steps=256, batch_size=64, n_epochs=1, log_std_init=-2.0)
    train("speed", "v0", episodes=2, out_dir=tmp_path, steps_per_episode=60, config=config)
    rows = list(
        csv.DictReader(
            ln for ln in (tmp_path / "episodes.csv").read_text().splitlines() if ln[:1] != "#"
        )
    )
    assert len(rows) >= 2
    for row in rows:
        assert float(row["policy_std"]) == pytest.approx(math.exp(-2.0), abs=1e-4)
        assert 0.0 <= float(row["clipped_share"]) < 0.05  # std 0.14: hardly ever past +-1
    saved = json.loads((tmp_path / "train.json").read_text())["ppo"]
    assert saved["log_std_init"] == -2.0 and saved["ent_coef"] == 0.0


def test_training_resumes_a_folder(tmp_path: Path) -> None:
    train("speed", "v0", episodes=3, out_dir=tmp_path, steps_per_episode=60, config=TINY)
    rows = len(
        [ln for ln in (tmp_path / "episodes.csv").read_text().splitlines() if ln[:1].isdigit()]
    )
    again = train(
        "speed", "v0", episodes=rows + 2, out_dir=tmp_path, steps_per_episode=60, config=TINY
    )
    assert again["episodes"] >= rows + 2


def test_a_finished_run_is_passed_not_saved_again(tmp_path: Path) -> None:
    """A resumed experiment calls train on its finished runs: their model and train.json
    (its training seconds) stay as they were."""
    first = train("speed", "v0", episodes=3, out_dir=tmp_path, steps_per_episode=60, config=TINY)
    model, record = (tmp_path / "model.zip").read_bytes(), (tmp_path / "train.json").read_text()
    again = train("speed", "v0", episodes=3, out_dir=tmp_path, steps_per_episode=60, config=TINY)
    assert again == json.loads(json.dumps(first)) and again["seconds"] > 0
    assert (tmp_path / "model.zip").read_bytes() == model
    assert (tmp_path / "train.json").read_text() == record
    other = train(
        "speed", "v0", episodes=3, out_dir=tmp_path, steps_per_episode=60, seed=7, config=TINY
    )  # another seed: not the finished run, trained on
    assert other["seed"] == 7


def test_unknown_controller_lists_the_choices(tmp_path: Path) -> None:
    with pytest.raises(TrainError, match="choose from: curve, speed"):
        train("brakes", "v0", episodes=1, out_dir=tmp_path)


def test_vectorised_training_in_processes(tmp_path: Path) -> None:
    figures = train(
        "speed", "v0", episodes=4, out_dir=tmp_path, steps_per_episode=40, config=TINY, envs=2
    )
    assert figures["episodes"] >= 4
    seeds = [
        ln.split(",")[1]
        for ln in (tmp_path / "episodes.csv").read_text().splitlines()
        if ln[:1].isdigit()
    ]
    assert any(int(s) >= 1_000_000 for s in seeds)  # the second process draws its own worlds


def test_a_killed_run_resumes_from_its_last_checkpoint(tmp_path: Path) -> None:
    """Killed after episode 5 with a checkpoint at 4: the resumed run keeps 4 rows and the
    checkpoint's model, and goes on from world seed + 4."""
    train(
        "speed",
        "v0",
        episodes=5,
        out_dir=tmp_path,
        steps_per_episode=40,
        config=TINY,
        checkpoint_every=2,
    )
    assert [p.name for p in (tmp_path / "checkpoints").iterdir()] == ["ep000004.zip"]
    (tmp_path / "model.zip").unlink()  # what a kill before the end leaves: no final model
    (tmp_path / "train.json").unlink()

    def rows() -> list[str]:
        text = (tmp_path / "episodes.csv").read_text()
        return [ln for ln in text.splitlines() if ln[:1].isdigit()]

    assert len(rows()) >= 5
    again = train(
        "speed",
        "v0",
        episodes=6,
        out_dir=tmp_path,
        steps_per_episode=40,
        config=TINY,
        checkpoint_every=2,
    )
    episodes = [int(r.split(",")[0]) for r in rows()]
    assert episodes[:6] == list(range(6)) and again["episodes"] >= 6
    seeds = [int(r.split(",")[1]) for r in rows()]
    assert seeds[4] == seeds[0] + 4  # episode 4 again on its own world


def test_a_finished_run_is_not_cut_back(tmp_path: Path) -> None:
    train("speed", "v0", episodes=3, out_dir=tmp_path, steps_per_episode=40, config=TINY)
    before = (tmp_path / "episodes.csv").read_text()
    train("speed", "v0", episodes=3, out_dir=tmp_path, steps_per_episode=40, config=TINY)
    assert (tmp_path / "episodes.csv").read_text() == before
