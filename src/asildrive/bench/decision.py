"""``asildrive bench decision``: latency of one decision tick (rules, 4 agents, arbiter, PID)."""

from __future__ import annotations

import random
import statistics
import time

from asildrive.bench.states import random_state
from asildrive.defaults import TICK_S
from asildrive.numeric import percentile
from asildrive.stack import DecisionStack

WARMUP_TICKS = 200


def bench_decision(n_states: int = 10_000, seed: int = 0) -> dict[str, float]:
    """Time ``DecisionStack.step`` over ``n_states`` varied states; figures in milliseconds.

    States are drawn one at a time outside the timed region, so the heap stays the size of a
    drive's (garbage collection stays on, as it would in a real drive)."""
    rng = random.Random(seed)
    stack = DecisionStack(seed=seed)
    for i in range(WARMUP_TICKS):
        stack.step(random_state(rng, i * TICK_S))
    latencies = []
    clock = time.perf_counter_ns
    for i in range(WARMUP_TICKS, WARMUP_TICKS + n_states):
        state = random_state(rng, i * TICK_S)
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
