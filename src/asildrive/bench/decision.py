"""``asildrive bench decision``: latency of one decision tick (rules, 4 agents, arbiter, PID)."""

from __future__ import annotations

import statistics
import time

from asildrive.bench.states import random_states
from asildrive.stack import DecisionStack

WARMUP_TICKS = 200


def percentile(sorted_values: list[float], q: float) -> float:
    """Nearest-rank percentile of an ascending list (q in [0, 100])."""
    if not sorted_values:
        return float("nan")
    rank = max(1, min(len(sorted_values), round(q / 100.0 * len(sorted_values) + 0.5)))
    return sorted_values[rank - 1]


def bench_decision(n_states: int = 10_000, seed: int = 0) -> dict[str, float]:
    """Time ``DecisionStack.step`` over ``n_states`` varied states; figures in milliseconds."""
    states = random_states(n_states + WARMUP_TICKS, seed)
    stack = DecisionStack(seed=seed)
    for state in states[:WARMUP_TICKS]:
        stack.step(state)
    latencies = []
    clock = time.perf_counter_ns
    for state in states[WARMUP_TICKS:]:  # garbage collection stays on, as in a real drive
        t0 = clock()
        stack.step(state)
        latencies.append((clock() - t0) / 1e6)
    latencies.sort()
    return {
        "ticks": float(len(latencies)),
        "p50_ms": percentile(latencies, 50),
        "p99_ms": percentile(latencies, 99),
        "max_ms": latencies[-1],
        "mean_ms": statistics.fmean(latencies),
        "ticks_per_s": 1e3 / statistics.fmean(latencies),
    }
