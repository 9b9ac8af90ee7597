"""``asildrive bench soak``: many ticks in one process, looking for leaks and drift.

One process and one SUMO session reused across episodes (as a campaign's worker does): episodes
of the default random scenario with successive seeds, the default stack driver, privileged
perception, each episode's trace and summary written into a scratch folder that is removed
after it. Every ``sample_every`` ticks it samples the resident memory (``/proc/self/statm``),
the open file descriptors (``/proc/self/fd``), the threads and the child processes, and the
latency of the ticks since the last sample (world step + perception + driver + trace line,
p50 / p99).

The verdicts, after a warm-up (the first 10 % of the ticks): RSS within 5 % of its value at the
end of the warm-up at every later sample; the same descriptors, threads and children at the end
as after the warm-up (descriptors within 2); the tick p99 of the last 10 % of the ticks over
that of the first 10 % after the warm-up at most 1.5 (the machines it runs on are shared: one
sample window's p99 is noisy, a leak's drift is not).
"""

from __future__ import annotations

import array
import dataclasses
import os
import shlex
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

from asildrive.drivers.registry import make_driver
from asildrive.episode import Episode
from asildrive.numeric import percentile
from asildrive.world.scenario import load_scenario

WARMUP_SHARE = 0.10
RSS_LIMIT_PCT = 5.0
FD_SLACK = 2
P99_DRIFT_LIMIT = 1.5
PROC = Path("/proc/self")


def rss_bytes() -> int | None:
    """Resident set size of this process (Linux: /proc/self/statm), None elsewhere."""
    try:
        pages = int((PROC / "statm").read_text().split()[1])
    except (OSError, IndexError, ValueError):
        return None
    return pages * os.sysconf("SC_PAGE_SIZE")


def open_fds() -> int | None:
    try:
        return len(os.listdir(PROC / "fd")) - 1  # less the descriptor listdir itself holds
    except OSError:
        return None


def os_threads() -> int | None:
    """Threads of the process as the kernel counts them (SUMO's own included)."""
    try:
        return len(os.listdir(PROC / "task"))
    except OSError:
        return None


def children() -> int | None:
    """Child processes of every thread of this process (a SUMO or worker left running)."""
    try:
        found = set()
        for task in os.listdir(PROC / "task"):
            found.update((PROC / "task" / task / "children").read_text().split())
    except OSError:
        return None
    return len(found)


@dataclasses.dataclass
class Sample:
    tick: int  # ticks done when it was taken
    episode: int  # episodes started
    rss_mb: float | None
    fds: int | None
    threads: int | None
    python_threads: int
    children: int | None
    p50_ms: float | None  # the ticks since the previous sample
    p99_ms: float | None


def _sample(tick: int, episode: int, window: list[float]) -> Sample:
    rss = rss_bytes()
    window = sorted(window)
    return Sample(
        tick,
        episode,
        None if rss is None else rss / 2**20,
        open_fds(),
        os_threads(),
        threading.active_count(),
        children(),
        percentile(window, 50) if window else None,
        percentile(window, 99) if window else None,
    )


def _commit() -> str | None:
    try:
        return subprocess.run(
            ["git", "rev-parse", "HEAD"], capture_output=True, text=True, timeout=10, check=True
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None


def soak(
    ticks: int = 100_000,
    seed: int = 0,
    sample_every: int | None = None,
    trace: bool = True,
    progress: Any = None,
) -> dict[str, Any]:
    """Drive ``ticks`` ticks of episodes seeded ``seed``, ``seed + 1``, ...; the figures and
    the verdicts (see the module docstring). ``progress(sample)`` is called at each sample."""
    from asildrive.world.factory import make_world

    every = sample_every or max(50, ticks // 200)
    warmup = max(every, int(ticks * WARMUP_SHARE) // every * every)
    started = time.time()
    world = make_world()
    samples = [_sample(0, 0, [])]
    window: list[float] = []
    latencies = array.array("d")  # every tick's latency [ms], for the drift
    done = episodes = 0
    scratch = Path(tempfile.mkdtemp(prefix="asildrive-soak-"))
    try:
        while done < ticks:
            scenario = load_scenario("random", seed + episodes)
            steps = min(scenario.steps, ticks - done)
            folder = scratch / f"ep{episodes:05d}"
            episode = Episode(
                world,
                make_driver("stack"),
                None,
                scenario,
                seed + episodes,
                out_dir=folder,
                steps=steps,
                trace=trace,
            )
            episodes += 1
            episode.reset()
            try:
                over = False
                while not over:
                    t0 = time.perf_counter()
                    decision, command = episode.decide()
                    over = episode.act(command, decision)
                    window.append((time.perf_counter() - t0) * 1e3)
                    latencies.append(window[-1])
                    done += 1
                    if done % every == 0:
                        samples.append(_sample(done, episodes, window))
                        window = []
                        if progress:
                            progress(samples[-1])
            finally:
                episode.finish()
            shutil.rmtree(folder, ignore_errors=True)
        if window:
            samples.append(_sample(done, episodes, window))
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    result = verdicts(samples, warmup, latencies)
    return {
        "command": "asildrive " + shlex.join(sys.argv[1:]),
        "commit": _commit(),
        "started_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime(started)),
        "wall_s": time.time() - started,
        "ticks": done,
        "episodes": episodes,
        "seeds": [seed, seed + episodes - 1],
        "scenario": "random",
        "driver": "stack",
        "perception": "privileged",
        "trace": trace,
        "sample_every": every,
        "warmup_ticks": warmup,
        **result,
        "samples": [dataclasses.asdict(s) for s in samples],
    }


def _ratio(a: float | None, b: float | None) -> float | None:
    return None if a is None or b is None or b == 0 else a / b


def _p(values: Any, q: float) -> float | None:
    return percentile(sorted(values), q) if len(values) else None


def verdicts(samples: list[Sample], warmup: int, latencies: Any) -> dict[str, Any]:
    """RSS, descriptors, threads, children and tick p99 after the warm-up; a pass per
    criterion (None where /proc gave nothing) and ``pass``: all of them. ``latencies``: every
    tick's latency in ms, in order."""
    after = [s for s in samples if s.tick >= warmup] or samples[-1:]
    base, end = after[0], after[-1]
    rss = [s.rss_mb for s in after if s.rss_mb is not None]
    rss_dev = max(abs(r - rss[0]) / rss[0] * 100.0 for r in rss) if rss else None
    tenth = max(1, (len(latencies) - warmup) // 10)
    first_tenth = latencies[warmup : warmup + tenth]
    last_tenth = latencies[len(latencies) - tenth :] if len(latencies) > warmup else []
    windows = [s.p99_ms for s in after[1:] if s.p99_ms is not None]

    def same(field: str, slack: int = 0) -> dict[str, Any]:
        a, b = getattr(base, field), getattr(end, field)
        ok = None if a is None or b is None else abs(b - a) <= slack
        peak = max((getattr(s, field) or 0) for s in after)
        return {"after_warmup": a, "end": b, "max": peak, "pass": ok}

    first, last = _p(first_tenth, 99), _p(last_tenth, 99)
    drift = _ratio(last, first)
    figures = {
        "rss": {
            "start_mb": samples[0].rss_mb,
            "after_warmup_mb": base.rss_mb,
            "end_mb": end.rss_mb,
            "max_mb": max(rss) if rss else None,
            "max_deviation_pct": rss_dev,
            "end_change_pct": None if not rss else (rss[-1] - rss[0]) / rss[0] * 100.0,
            "limit_pct": RSS_LIMIT_PCT,
            "pass": None if rss_dev is None else rss_dev <= RSS_LIMIT_PCT,
        },
        "fds": {"start": samples[0].fds, **same("fds", FD_SLACK), "slack": FD_SLACK},
        "threads": {"start": samples[0].threads, **same("threads")},
        "children": {"start": samples[0].children, **same("children")},
        "tick_p99": {
            "ticks_each": tenth,
            "first_ms": first,
            "last_ms": last,
            "first_p50_ms": _p(first_tenth, 50),
            "last_p50_ms": _p(last_tenth, 50),
            "window_p99_min_ms": min(windows, default=None),
            "window_p99_max_ms": max(windows, default=None),
            "drift_ratio": drift,
            "limit": P99_DRIFT_LIMIT,
            "pass": None if drift is None else drift <= P99_DRIFT_LIMIT,
        },
    }
    checks = [f["pass"] for f in figures.values()]
    figures["pass"] = all(c is not False for c in checks) and any(c is not None for c in checks)
    return figures
