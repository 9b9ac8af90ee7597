"""The paper's curve-reward experiment (section 5): train V0-V3, then its two figures and a table.

``run_curve_rewards`` trains every version into ``OUT/<version>/`` (resumable, one process per
version, ``jobs`` at a time), then ``plot_curve_rewards`` reads only the per-episode CSVs, so
``--plot-only`` regenerates the figures and the table from committed results.

Figure 1 (learning dynamics): trailing-50-episode medians of the lane error, the steering-change
magnitude, the curve-oscillation rate and the curve exposure (steps in curves), per version.
Figure 2 (end of training, the last 200 episodes): boxes at the median and IQR, whiskers at the
10th-90th percentiles, episode points, and the exposure-weighted curve-oscillation rate as a
diamond. The table sets our figures beside the paper's.
"""

from __future__ import annotations

import csv
import dataclasses
from pathlib import Path
from typing import Any

import numpy as np

from asildrive.defaults import EPISODE_TICKS
from asildrive.evaluation.batch import Where
from asildrive.evaluation.executor import Worker
from asildrive.evaluation.progress import BatchProgress
from asildrive.rl.train import TrainError

VERSIONS = ("v0", "v1", "v2", "v3")
TRAILING = 50
FINAL = 200

# the paper's reported numbers (section 5): trailing-50 medians at episode 1,000 and final-200
PAPER_AT_1000 = {
    "v0": {"curve_steps": 21.5},
    "v1": {"curve_steps": 101.5, "curve_oscillation_rate": 0.4969},
    "v2": {
        "curve_steps": 187.5,
        "avg_lane_error": 0.0849,
        "steering_smoothness": 0.3708,
        "curve_oscillation_rate": 0.4799,
    },
    "v3": {"curve_steps": 193.5, "avg_lane_error": 0.0514, "curve_oscillation_rate": 0.4589},
}
PAPER_FINAL = {
    "v0": {"avg_lane_error": 0.0780, "weighted_oscillation": 0.4318, "curve_steps": 113.0},
    "v1": {"avg_lane_error": 0.0733, "weighted_oscillation": 0.4918, "curve_steps": 99.0},
    "v2": {"avg_lane_error": 0.0770, "weighted_oscillation": 0.4761, "curve_steps": 135.5},
    "v3": {
        "avg_lane_error": 0.0627,
        "weighted_oscillation": 0.4527,
        "curve_steps": 160.0,
        "steering_smoothness": 0.3119,
    },
}
METRICS = ("avg_lane_error", "steering_smoothness", "curve_oscillation_rate", "curve_steps")
LABELS = {
    "avg_lane_error": "lane error [m]",
    "steering_smoothness": "steering change",
    "curve_oscillation_rate": "curve oscillation rate",
    "curve_steps": "curve steps",
}


@dataclasses.dataclass(frozen=True)
class TrainJob:
    """One training run of the experiment: a reward version and a seed."""

    version: str
    seed: int
    episodes: int
    out: Path
    steps: int
    observation: str = "paper"
    acts: str = "curves"
    log_std_init: float = 0.0
    ent_coef: float = 0.0

    @property
    def key(self) -> str:
        return self.version


def train_one(job: TrainJob) -> dict[str, Any]:
    """One version's training in this worker (one torch thread: see ``rl.train``)."""
    from asildrive.rl.train import PPOConfig, train

    return train(
        "curve",
        job.version,
        job.episodes,
        job.out / job.version,
        seed=job.seed,
        steps_per_episode=job.steps,
        observation=job.observation,
        acts=job.acts,
        config=PPOConfig(log_std_init=job.log_std_init, ent_coef=job.ent_coef),
    )


def run_curve_rewards(
    out: Path,
    episodes: int = 1000,
    *,
    versions: tuple[str, ...] = VERSIONS,
    seed: int = 0,
    where: Where | None = None,
    steps: int = EPISODE_TICKS,
    progress: bool = False,
    observation: str = "paper",
    acts: str = "curves",
    log_std_init: float = 0.0,
    ent_coef: float = 0.0,
) -> list[dict[str, Any]]:
    """Train each version (a worker each; libsumo allows one simulation per process), on the
    batch executor ``where`` (the process pool by default), with a bar of the training runs
    done; a failed run raises. ``observation``: the paper's (Table 3) or ours (an ablation)."""
    out.mkdir(parents=True, exist_ok=True)
    jobs = [
        TrainJob(v, seed, episodes, out, steps, observation, acts, log_std_init, ent_coef)
        for v in versions
    ]
    with BatchProgress(len(jobs), 0, progress, unit="training runs") as bar:
        outcomes = (where or Where(workers=2)).run(jobs, Worker(train_one), bar.update)
    failed = [f"{o.job.version}: {o.error}" for o in outcomes if not o.ok]
    if failed:
        raise TrainError("training failed: " + "; ".join(failed))
    plot_curve_rewards(out, versions)
    return [o.value for o in outcomes]


def read_episodes(path: Path) -> dict[str, np.ndarray]:
    rows = [
        r
        for r in csv.DictReader(
            line for line in path.read_text().splitlines() if not line.startswith("#")
        )
    ]
    return {m: np.array([float(r[m]) for r in rows]) for m in METRICS}


def trailing_median(values: np.ndarray, window: int = TRAILING) -> np.ndarray:
    return np.array([np.median(values[max(0, i - window + 1) : i + 1]) for i in range(len(values))])


def weighted_oscillation(data: dict[str, np.ndarray]) -> float:
    """Exposure-weighted curve-oscillation rate: total curve sign changes / total curve steps."""
    steps = data["curve_steps"]
    total = float(np.sum(steps))
    return float(np.sum(data["curve_oscillation_rate"] * steps) / total) if total else 0.0


def plot_curve_rewards(out: Path, versions: tuple[str, ...] = VERSIONS) -> dict[str, Any]:
    """Figures and table from ``OUT/<version>/episodes.csv`` only (``--plot-only``)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data = {
        v: read_episodes(out / v / "episodes.csv")
        for v in versions
        if (out / v / "episodes.csv").exists()
    }
    fig, axes = plt.subplots(2, 2, figsize=(11, 7))
    for ax, metric in zip(axes.flat, METRICS, strict=True):
        for v, d in data.items():
            ax.plot(trailing_median(d[metric]), label=v.upper())
        ax.set_title(f"trailing-{TRAILING} median {LABELS[metric]}")
        ax.set_xlabel("episode")
    axes.flat[0].legend()
    fig.tight_layout()
    fig.savefig(out / "learning_dynamics.png", dpi=110)
    plt.close(fig)
    _box_figure(plt, data, out / "final_200.png")
    table = _table(data)
    (out / "table.md").write_text(table)
    return {"versions": list(data), "table": table}


def _box_figure(plt: Any, data: dict[str, dict[str, np.ndarray]], path: Path) -> None:
    fig, axes = plt.subplots(1, 4, figsize=(14, 4))
    for ax, metric in zip(axes, METRICS, strict=True):
        finals = [d[metric][-FINAL:] for d in data.values()]
        ax.boxplot(finals, whis=(10, 90), showfliers=False)
        for k, values in enumerate(finals, start=1):
            ax.scatter(
                np.full(len(values), k) + np.linspace(-0.15, 0.15, len(values)),
                values,
                s=4,
                alpha=0.4,
            )
        if metric == "curve_oscillation_rate":
            rates = [
                weighted_oscillation({m: d[m][-FINAL:] for m in METRICS}) for d in data.values()
            ]
            ax.scatter(
                range(1, len(rates) + 1),
                rates,
                marker="D",
                color="black",
                zorder=3,
                label="exposure-weighted",
            )
            ax.legend(fontsize=7)
        ax.set_xticks(range(1, len(data) + 1), [v.upper() for v in data])
        ax.set_title(LABELS[metric])
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _fmt(value: float | None) -> str:
    return "-" if value is None else f"{value:.4g}"


def _table(data: dict[str, dict[str, np.ndarray]]) -> str:
    lines = [
        "| version | episodes | final-200 median lane error (ours / paper) | final-200 "
        "median steering change | exposure-weighted oscillation | median curve steps |",
        "|---|---|---|---|---|---|",
    ]
    for v, d in data.items():
        final = {m: d[m][-FINAL:] for m in METRICS}
        paper = PAPER_FINAL.get(v, {})
        lines.append(
            f"| {v.upper()} | {len(d['curve_steps'])} "
            f"| {_fmt(float(np.median(final['avg_lane_error'])))} / "
            f"{_fmt(paper.get('avg_lane_error'))} "
            f"| {_fmt(float(np.median(final['steering_smoothness'])))} / "
            f"{_fmt(paper.get('steering_smoothness'))} "
            f"| {_fmt(weighted_oscillation(final))} / {_fmt(paper.get('weighted_oscillation'))} "
            f"| {_fmt(float(np.median(final['curve_steps'])))} / "
            f"{_fmt(paper.get('curve_steps'))} |"
        )
    return "\n".join(lines) + "\n"
