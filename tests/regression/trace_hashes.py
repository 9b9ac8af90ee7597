"""Trace and summary hashes of the regression episodes, made with the public ``asildrive run``.

The episodes: every named scenario (``world/scenarios/*.yaml``, seed 0) and ``random`` seeds
1-5, privileged perception, the scenario's own length; and ``random`` seeds 1 and 2 in sensor
perception (camera and LiDAR), 120 ticks. Each trace line is hashed after dropping
the timing fields and mapping renamed keys and Enum spellings back to their old names
(:data:`KEY_RENAMES`, :data:`VALUE_RENAMES`: renames only, never a changed number). A change
that alters behaviour on purpose regenerates the file and says why in its commit::

    .venv/bin/python tests/regression/trace_hashes.py --write

``test_trace_hashes.py`` reruns the episodes and compares line by line.
"""

from __future__ import annotations

import argparse
import hashlib
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import orjson

HASHES = Path(__file__).with_name("trace_hashes.json")
SCENARIOS = Path(__file__).parents[2] / "src" / "asildrive" / "world" / "scenarios"
RANDOM_SEEDS = (1, 2, 3, 4, 5)
SENSOR_SEEDS = (1, 2)
SENSOR_TICKS = 120

# Fields that may differ between two runs of the same scenario and seed.
TIMING_KEYS = frozenset(
    {"latency_ms", "deadline_overrun", "overruns_total", "tick_latency_ms", "deadline_overruns"}
)
# new key -> the key's name in the hashed (pre-redesign) trace
KEY_RENAMES: dict[str, str] = {"road_id": "edge"}  # ego.road_id was ego.edge
# key (old name) -> {new spelling -> old spelling}, for Enum values whose spelling changed
VALUE_RENAMES: dict[str, dict[str, str]] = {}
# dotted key path (old names, list levels left out) -> {new spelling -> old spelling}: a value
# rename scoped to one place (``perception.traffic_light.state`` already spelt "red")
PATH_VALUE_RENAMES: dict[str, dict[str, str]] = {
    "lights.state": {"red": "r", "yellow": "y", "green": "g"},  # SignalState.state: an Enum
}


def cases() -> dict[str, list[str]]:
    """Every regression episode: its key and its ``asildrive run`` options, in a fixed order."""
    out = {
        f"{name}:0": ["--scenario", name, "--seed", "0"]
        for name in sorted(p.stem for p in SCENARIOS.glob("*.yaml"))
    }
    out.update({f"random:{s}": ["--scenario", "random", "--seed", str(s)] for s in RANDOM_SEEDS})
    sensor = ["--perception", "sensor", "--steps", str(SENSOR_TICKS)]
    out.update(
        {
            f"sensor:random:{s}": ["--scenario", "random", "--seed", str(s), *sensor]
            for s in SENSOR_SEEDS
        }
    )
    return out


def normalized(value: Any, key: str = "", path: str = "") -> Any:
    """Drop timing fields and undo renames, recursively (``path``: the dotted old keys)."""
    if isinstance(value, dict):
        out = {}
        for k, v in value.items():
            old = KEY_RENAMES.get(k, k)
            if old not in TIMING_KEYS:
                out[old] = normalized(v, old, f"{path}.{old}" if path else old)
        return out
    if isinstance(value, list):
        return [normalized(v, key, path) for v in value]
    if isinstance(value, str) and path in PATH_VALUE_RENAMES:
        return PATH_VALUE_RENAMES[path].get(value, value)
    if isinstance(value, str) and key in VALUE_RENAMES:
        return VALUE_RENAMES[key].get(value, value)
    return value


def digest(data: Any) -> str:
    return hashlib.sha256(orjson.dumps(normalized(data), option=orjson.OPT_SORT_KEYS)).hexdigest()[
        :16
    ]


def run_case(cli: str, key: str, options: list[str], work: Path) -> dict[str, Any]:
    """Run one episode with the CLI; the hash of each trace line and of the summary."""
    out = work / key.replace(":", "_")
    cmd = [cli, "run", *options, "--out", str(out), "--json"]
    subprocess.run(cmd, check=True, capture_output=True)
    lines = (out / "trace.jsonl").read_bytes().splitlines()
    summary = orjson.loads((out / "summary.json").read_bytes())
    return {
        "ticks": [digest(orjson.loads(line)) for line in lines],
        "summary": digest(summary),
    }


def run_all(cli: str, jobs: int = 2) -> dict[str, Any]:
    with tempfile.TemporaryDirectory() as tmp, ThreadPoolExecutor(jobs) as pool:
        futures = {
            key: pool.submit(run_case, cli, key, options, Path(tmp))
            for key, options in cases().items()
        }
        return {key: f.result() for key, f in futures.items()}


def default_cli() -> str:
    return str(Path(sys.executable).with_name("asildrive"))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", action="store_true", help="write trace_hashes.json")
    parser.add_argument("--commit", default="", help="the commit the hashes were made on")
    args = parser.parse_args()
    results = run_all(default_cli())
    if args.write:
        commit = (
            args.commit
            or subprocess.run(
                ["git", "rev-parse", "HEAD"], capture_output=True, text=True, check=True
            ).stdout.strip()
        )
        data = {"commit": commit, "cases": results}
        HASHES.write_bytes(orjson.dumps(data, option=orjson.OPT_INDENT_2 | orjson.OPT_SORT_KEYS))
    for key, r in results.items():
        print(key, len(r["ticks"]), r["summary"])


if __name__ == "__main__":
    main()
