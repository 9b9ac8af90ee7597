"""The paper's curve-reward experiment (section 5): train V0-V3 on several seeds, then its two
figures and the tables.

``run_curve_rewards`` trains every version on every seed into ``OUT/<version>/seed<k>/``
(resumable, one process per run, ``jobs`` at a time; seed k seeds PPO and draws its worlds from
``k * WORLD_STRIDE``, so episode n of every version on seed k drives the same world), then
drives each final policy deterministically on the held-out worlds (``rl.heldout``:
``heldout.csv``). ``plot_curve_rewards`` reads only the CSVs, so ``--plot-only`` regenerates the
figures and tables from committed results (a one-seed folder of the first run, with
``OUT/<version>/episodes.csv``, reads as seed 0).

Across seeds each figure is the interquartile mean (IQM, the mean of the middle half) of the
per-seed values with a percentile-bootstrap 95 % interval over seeds (``seed_interval``; one
task, so the stratified bootstrap is a bootstrap over seeds).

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
from asildrive.rl.config import PPOConfig
from asildrive.rl.heldout import HELD_OUT_SEED, WORLD_STRIDE, evaluate_curve_policy, write_rows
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


# the curve experiment's exploration, chosen from one-seed pilots (README, "Towards the 5-seed
# run"): std 0.37 learned V0 fastest (no off-road from episode 100; std 1 needed 300, std 0.14
# 500), kept V1 from saturating (clipped share <= 1.2 %, 98 % at std 1) and let V2 and V3 learn
EXPLORATION_LOG_STD = -1.0


@dataclasses.dataclass(frozen=True)
class TrainJob:
    """One training run of the experiment: a reward version on a seed, then its held-out
    evaluation."""

    version: str
    seed: int
    episodes: int
    out: Path
    steps: int
    observation: str = "paper"
    acts: str = "curves"
    log_std_init: float = EXPLORATION_LOG_STD
    ent_coef: float = PPOConfig.ent_coef
    held_out: int = 100
    squash: str = PPOConfig.squash

    @property
    def key(self) -> str:
        return f"{self.version}/seed{self.seed}"

    @property
    def folder(self) -> Path:
        return self.out / self.version / f"seed{self.seed}"


def train_one(job: TrainJob) -> dict[str, Any]:
    """One run in this worker (one torch thread: see ``rl.train``): train, then drive the final
    policy on the held-out worlds."""
    from asildrive.rl.train import current_commit, train

    figures = train(
        "curve",
        job.version,
        job.episodes,
        job.folder,
        seed=job.seed * WORLD_STRIDE,
        steps_per_episode=job.steps,
        observation=job.observation,
        acts=job.acts,
        config=PPOConfig(log_std_init=job.log_std_init, ent_coef=job.ent_coef, squash=job.squash),
    )
    done = job.folder / "heldout.csv"
    trained = f"# trained episodes: {figures['episodes']}\n"
    fresh = done.is_file() and trained in done.read_text() and _data_rows(done) == job.held_out
    if job.held_out and not fresh:  # a resumed experiment drives each final policy once
        rows = evaluate_curve_policy(
            job.folder / "policy.npz",
            job.held_out,
            observation=job.observation,
            acts=job.acts,
            steps=job.steps,
        )
        header = (
            f"# held-out worlds from seed {HELD_OUT_SEED}, {job.held_out} worlds, the policy's "
            f"mean; {job.version} seed {job.seed}\n# commit: {current_commit()}\n{trained}"
        )
        write_rows(job.folder / "heldout.csv", rows, header)
    return figures


def _data_rows(path: Path) -> int:
    """The data rows of a CSV with ``#`` lines and a header (0 when there is none)."""
    if not path.is_file():
        return 0
    lines = [ln for ln in path.read_text().splitlines() if ln and not ln.startswith("#")]
    return max(len(lines) - 1, 0)


def run_curve_rewards(
    out: Path,
    episodes: int = 1000,
    *,
    versions: tuple[str, ...] = VERSIONS,
    seed: int = 0,
    seeds: int = 1,
    held_out: int = 100,
    where: Where | None = None,
    steps: int = EPISODE_TICKS,
    progress: bool = False,
    observation: str = "paper",
    acts: str = "curves",
    log_std_init: float = EXPLORATION_LOG_STD,
    ent_coef: float = PPOConfig.ent_coef,
    squash: str = PPOConfig.squash,
) -> list[dict[str, Any]]:
    """Train each version on seeds ``seed .. seed + seeds - 1`` (a worker per run; libsumo
    allows one simulation per process), on the batch executor ``where`` (the process pool by
    default), with a bar of the runs done; a failed run raises. ``observation``: the paper's
    (Table 3) or ours (an ablation)."""
    out.mkdir(parents=True, exist_ok=True)
    options = (observation, acts, log_std_init, ent_coef, held_out, squash)
    jobs = [
        TrainJob(v, k, episodes, out, steps, *options)
        for k in range(seed, seed + seeds)
        for v in versions
    ]
    with BatchProgress(len(jobs), 0, progress, unit="training runs") as bar:
        outcomes = (where or Where(workers=2)).run(jobs, Worker(train_one), bar.update)
    failed = [f"{o.job.key}: {o.error}" for o in outcomes if not o.ok]
    if failed:
        raise TrainError("training failed: " + "; ".join(failed))
    plot_curve_rewards(out, versions)
    return [o.value for o in outcomes]


def runs(out: Path, version: str) -> list[Path]:
    """A version's run folders, by seed (the first run's one-seed layout reads as seed 0)."""
    folder = out / version
    seeded = sorted(
        (p for p in folder.glob("seed*") if (p / "episodes.csv").exists()),
        key=lambda p: int(p.name[4:]) if p.name[4:].isdigit() else 0,
    )
    return seeded or ([folder] if (folder / "episodes.csv").exists() else [])


def iqm(values: np.ndarray) -> float:
    """The interquartile mean: the mean of the middle half (all of one or two values)."""
    x = np.sort(np.asarray(values, dtype=float))
    cut = int(np.floor(len(x) * 0.25))
    return float(np.mean(x[cut : len(x) - cut])) if len(x) else float("nan")


def seed_interval(values: list[float], n: int = 10_000, rng_seed: int = 0) -> dict[str, Any]:
    """IQM and median across seeds, and the percentile-bootstrap 95 % interval of the IQM."""
    x = np.asarray(values, dtype=float)
    if not len(x):
        return {"iqm": None, "median": None, "ci95": None, "seeds": 0}
    rng = np.random.default_rng(rng_seed)
    boots = [iqm(x[rng.integers(0, len(x), len(x))]) for _ in range(n)]
    lo, hi = np.percentile(boots, [2.5, 97.5])
    return {
        "iqm": iqm(x),
        "median": float(np.median(x)),
        "ci95": [float(lo), float(hi)],
        "seeds": len(x),
    }


def read_rows(path: Path) -> list[dict[str, str]]:
    return list(
        csv.DictReader(line for line in path.read_text().splitlines() if not line.startswith("#"))
    )


def read_episodes(path: Path) -> dict[str, np.ndarray]:
    rows = read_rows(path)
    return {m: np.array([float(r[m]) for r in rows]) for m in METRICS}


def trailing_median(values: np.ndarray, window: int = TRAILING) -> np.ndarray:
    return np.array([np.median(values[max(0, i - window + 1) : i + 1]) for i in range(len(values))])


def weighted_oscillation(data: dict[str, np.ndarray]) -> float:
    """Exposure-weighted curve-oscillation rate: total curve sign changes / total curve steps."""
    steps = data["curve_steps"]
    total = float(np.sum(steps))
    return float(np.sum(data["curve_oscillation_rate"] * steps) / total) if total else 0.0


def plot_curve_rewards(out: Path, versions: tuple[str, ...] = VERSIONS) -> dict[str, Any]:
    """Figures and tables from ``OUT/<version>/[seed<k>/]episodes.csv`` and ``heldout.csv``
    only (``--plot-only``)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data = {v: [read_episodes(r / "episodes.csv") for r in runs(out, v)] for v in versions}
    data = {v: d for v, d in data.items() if d}
    held = {
        v: [read_rows(r / "heldout.csv") for r in runs(out, v) if (r / "heldout.csv").exists()]
        for v in data
    }
    fig, axes = plt.subplots(2, 2, figsize=(11, 7))
    for ax, metric in zip(axes.flat, METRICS, strict=True):
        for v, seeds in data.items():
            n = min(len(d[metric]) for d in seeds)
            curves = np.array([trailing_median(d[metric][:n]) for d in seeds])
            line = ax.plot(np.median(curves, axis=0), label=f"{v.upper()} ({len(seeds)} seeds)")
            if len(seeds) > 1:
                lo, hi = np.percentile(curves, [25, 75], axis=0)
                ax.fill_between(range(n), lo, hi, alpha=0.2, color=line[0].get_color())
        ax.set_title(f"trailing-{TRAILING} median {LABELS[metric]}")
        ax.set_xlabel("episode")
    axes.flat[0].legend()
    fig.tight_layout()
    fig.savefig(out / "learning_dynamics.png", dpi=110)
    plt.close(fig)
    pooled = {
        v: {m: np.concatenate([d[m][-FINAL:] for d in seeds]) for m in METRICS}
        for v, seeds in data.items()
    }
    _box_figure(plt, pooled, out / "final_200.png")
    table = _tables(data, held)
    (out / "table.md").write_text(table)
    return {"versions": list(data), "table": table}


def _box_figure(plt: Any, data: dict[str, dict[str, np.ndarray]], path: Path) -> None:
    """The last 200 episodes of every seed, pooled per version."""
    fig, axes = plt.subplots(1, 4, figsize=(14, 4))
    for ax, metric in zip(axes, METRICS, strict=True):
        finals = [d[metric] for d in data.values()]
        ax.boxplot(finals, whis=(10, 90), showfliers=False)
        for k, values in enumerate(finals, start=1):
            ax.scatter(
                np.full(len(values), k) + np.linspace(-0.15, 0.15, len(values)),
                values,
                s=4,
                alpha=0.4,
            )
        if metric == "curve_oscillation_rate":
            rates = [weighted_oscillation(d) for d in data.values()]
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


def _cell(per_seed: list[float], paper: float | None = None) -> str:
    """``IQM [lo, hi]`` across seeds, with the paper's figure after a slash."""
    st = seed_interval(per_seed)
    if st["iqm"] is None:
        return "-"
    lo, hi = st["ci95"]
    text = f"{_fmt(st['iqm'])} [{_fmt(lo)}, {_fmt(hi)}]"
    return text + (f" / {_fmt(paper)}" if paper is not None else "")


AT_1000 = ("curve_steps", "avg_lane_error", "steering_smoothness", "curve_oscillation_rate")
FINAL_METRICS = ("avg_lane_error", "steering_smoothness", "weighted_oscillation", "curve_steps")


def _final(d: dict[str, np.ndarray], metric: str) -> float:
    final = {m: d[m][-FINAL:] for m in METRICS}
    if metric == "weighted_oscillation":
        return weighted_oscillation(final)
    return float(np.median(final[metric]))


def _tables(data: dict[str, list], held: dict[str, list]) -> str:
    """The paper's two tables (at episode 1,000, the final 200) and the held-out one."""
    head = "| version | seeds | episodes |"
    at = [
        "At the last episode (the paper: 1,000), the trailing-50 median; IQM across seeds "
        "[95 % bootstrap CI] / the paper's. The curve oscillation rate is curve sign changes "
        "per curve step.",
        "",
        head + " " + " | ".join(LABELS[m] for m in AT_1000) + " |",
        "|---|---|---|" + "---|" * len(AT_1000),
    ]
    final = [
        "",
        "The final 200 episodes: each seed's median (the oscillation: its exposure-weighted rate,"
        " the sum of curve sign changes over the sum of curve steps); IQM across seeds [95 % "
        "bootstrap CI] / the paper's.",
        "",
        head + " lane error [m] | steering change | weighted curve oscillation | curve steps |",
        "|---|---|---|---|---|---|---|",
    ]
    out = [
        "",
        "Held-out worlds (the policy's mean, seeds from "
        f"{HELD_OUT_SEED}): each seed's median curve steps, off-road share, share of steps at "
        "full lock (|steer| >= 0.95); IQM across seeds [95 % bootstrap CI].",
        "",
        "| version | seeds | worlds | median curve steps | off-road share | saturated share |",
        "|---|---|---|---|---|---|",
    ]
    for v, seeds in data.items():
        episodes = min(len(d["curve_steps"]) for d in seeds)
        lead = f"| {v.upper()} | {len(seeds)} | {episodes} |"
        paper_at, paper_final = PAPER_AT_1000.get(v, {}), PAPER_FINAL.get(v, {})
        at.append(
            lead
            + " "
            + " | ".join(
                _cell([float(trailing_median(d[m])[-1]) for d in seeds], paper_at.get(m))
                for m in AT_1000
            )
            + " |"
        )
        final.append(
            lead
            + " "
            + " | ".join(
                _cell([_final(d, m) for d in seeds], paper_final.get(m)) for m in FINAL_METRICS
            )
            + " |"
        )
        rows = [r for r in held.get(v, []) if r]
        if rows:
            worlds = min(len(r) for r in rows)
            steps = [float(np.median([float(x["curve_steps"]) for x in r])) for r in rows]
            off = [float(np.mean([x["outcome"] == "off_road" for x in r])) for r in rows]
            sat = [float(np.mean([float(x["saturated_share"]) for x in r])) for r in rows]
            out.append(
                f"| {v.upper()} | {len(rows)} | {worlds} | {_cell(steps)} | {_cell(off)} "
                f"| {_cell(sat)} |"
            )
    return "\n".join(at + final + (out if len(out) > 5 else []) + _orderings(data)) + "\n"


# the paper's orderings, each (version, other, metric, sign): sign -1 "lower than", +1 "higher"
ORDERINGS = (
    ("v3", "v2", "avg_lane_error", -1),
    ("v3", "v0", "curve_steps", 1),
    ("v3", "v1", "curve_steps", 1),
    ("v3", "v2", "curve_steps", 1),
)


def paired_difference(a: list[float], b: list[float], n: int = 10_000) -> dict[str, Any]:
    """Mean of the per-seed differences ``a - b`` (seed k against seed k: the same worlds) and
    its percentile-bootstrap 95 % interval over seeds (None with fewer than two seeds)."""
    d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    if len(d) < 2:
        return {"mean": float(d.mean()) if len(d) else None, "ci95": None, "seeds": len(d)}
    rng = np.random.default_rng(0)
    boots = [float(d[rng.integers(0, len(d), len(d))].mean()) for _ in range(n)]
    lo, hi = np.percentile(boots, [2.5, 97.5])
    return {"mean": float(d.mean()), "ci95": [float(lo), float(hi)], "seeds": len(d)}


def _orderings(data: dict[str, list]) -> list[str]:
    """Whether the paper's orderings hold on our seeds (final 200 episodes, paired by seed)."""
    lines = [
        "",
        "The paper's orderings on the final 200 episodes, seed k against seed k (the same "
        "worlds): the mean difference [95 % bootstrap CI over seeds]; it holds when the whole "
        "interval is on the paper's side, fails when it is on the other, else tied.",
        "",
        "| ordering | seeds | difference | reading |",
        "|---|---|---|---|",
    ]
    for a, b, metric, sign in ORDERINGS:
        if a not in data or b not in data:
            continue
        k = min(len(data[a]), len(data[b]))
        diff = paired_difference(
            [_final(d, metric) for d in data[a][:k]], [_final(d, metric) for d in data[b][:k]]
        )
        word = "lower" if sign < 0 else "higher"
        claim = f"{a.upper()}'s {LABELS[metric]} {word} than {b.upper()}'s"
        if diff["ci95"] is None:
            reading, text = "one seed: not judged", _fmt(diff["mean"])
        else:
            lo, hi = diff["ci95"]
            side = (hi < 0) if sign < 0 else (lo > 0)
            other = (lo > 0) if sign < 0 else (hi < 0)
            reading = "holds" if side else "fails" if other else "tied"
            text = f"{_fmt(diff['mean'])} [{_fmt(lo)}, {_fmt(hi)}]"
        lines.append(f"| {claim} | {k} | {text} | {reading} |")
    return lines if len(lines) > 6 else []
