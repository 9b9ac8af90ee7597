"""``refine summarize``: the logged training episodes of a ``train`` folder as the paper's summary.

The summary the V0 prompt of Appendix B describes: ``steering_oscillations`` (steer sign
changes), ``steering_smoothness`` (mean |steer change| per step), ``curve_steering_oscillations``
(sign changes while ``is_curve``), ``avg_lane_error`` (mean |lane deviation|), outcome counts
(``collision``, ``off_road``, ``good_progress``, ``completed``; ``timeout`` if any) and progress;
each as the mean (and median) over the last ``last`` episodes, the end-of-training state.
"""

from __future__ import annotations

import csv
import json
import statistics
from collections import Counter
from pathlib import Path
from typing import Any

from asildrive.errors import UserError
from asildrive.serialization import read_json

METRICS = (
    "steering_oscillations",
    "steering_smoothness",
    "curve_steering_oscillations",
    "avg_lane_error",
    "curve_steps",
    "progress_m",
)
SCHEMA = "asildrive.refine.summary/1"


class SummaryError(UserError):
    """A train folder that cannot be summarised: one line, exit code 2."""


def read_rows(train_dir: Path) -> list[dict[str, str]]:
    path = Path(train_dir) / "episodes.csv"
    if not Path(train_dir).is_dir():
        raise SummaryError(f"no such train folder: {train_dir}")
    if not path.exists():
        raise SummaryError(f"no episodes.csv in {train_dir} (is it an 'asildrive train' folder?)")
    try:
        text = path.read_text()
    except UnicodeDecodeError as exc:
        raise SummaryError(f"{path}: not a text file (byte {exc.start} is not UTF-8)") from None
    lines = [ln for ln in text.splitlines() if not ln.startswith("#")]
    rows = list(csv.DictReader(lines))
    if not rows or "outcome" not in rows[0]:
        raise SummaryError(f"{path} holds no training episodes")
    if not text.endswith("\n") and None in rows[-1].values():  # stopped while writing it
        rows = rows[:-1]
        if not rows:
            raise SummaryError(f"{path} holds no complete training episode")
    if not all(str(r.get("episode", "")).isdigit() for r in rows):
        raise SummaryError(f"{path}: a row without an episode number (damaged?)")
    return rows


def summarize(train_dir: Path, last: int = 200) -> dict[str, Any]:
    rows = read_rows(train_dir)[-last:]
    info_path = Path(train_dir) / "train.json"
    info = (
        read_json(info_path, "a train folder's train.json", error=SummaryError)
        if info_path.exists()
        else {}
    )
    summary: dict[str, Any] = {
        "schema": SCHEMA,
        "train_dir": str(train_dir),
        "reward_version": info.get("reward"),
        "reward_file": info.get("reward_file"),
        "controller": info.get("controller"),
        "episodes": len(rows),
        "first_episode": int(rows[0]["episode"]),
        "outcomes": dict(Counter(r["outcome"] for r in rows)),
    }
    for name in METRICS:
        try:
            values = [float(r[name]) for r in rows]
        except (KeyError, ValueError):
            raise SummaryError(
                f"{train_dir}/episodes.csv: column {name!r} missing or not a number"
            ) from None
        summary[name] = {"mean": statistics.fmean(values), "median": statistics.median(values)}
    return summary


def write_summary(train_dir: Path, out: Path | None = None, last: int = 200) -> Path:
    data = summarize(train_dir, last)
    path = out or Path(train_dir) / "summary.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data, indent=2))
    return path
