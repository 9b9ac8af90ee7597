"""``asildrive fault-suite``: every fault of the catalogue on every chosen scenario, one seeded
episode per cell on the batch executor, then ``faults.json`` (every cell) and ``table.md``.

A cell's episode is the scenario's shipped template with the fault injected at the scenario's
start tick (``catalogue.SCENARIOS``), run long enough for the longest fault and the recovery
after it. Cells are deterministic by seed except the hang cells, which run at wall-clock pace
around the hang (which ticks the hung agent misses depends on the machine's timing). A passing
cell's trace is deleted; a failing cell keeps ``cells/<scenario>/<fault>/trace.jsonl``.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import orjson

from asildrive.agents.roster import DEFAULT_AGENTS
from asildrive.drivers.stack import StackConfig, StackDriver
from asildrive.episode import run_episode
from asildrive.evaluation.batch import Where
from asildrive.evaluation.executor import Worker
from asildrive.evaluation.faults.catalogue import (
    AGENT_TIMEOUT_S,
    FAULTS,
    HANG_S,
    RECOVERY_MARGIN_TICKS,
    SCENARIOS,
    TICK_LIMIT_S,
    Fault,
)
from asildrive.evaluation.faults.inject import (
    CheckpointFaultDriver,
    LatencySpikeDriver,
    TimedDriver,
    faulty_agents,
    orchestrator_options,
    with_sensor_faults,
)
from asildrive.evaluation.faults.metrics import cell_metrics, unmet_requirements
from asildrive.messages import AgentName
from asildrive.numeric import percentile
from asildrive.orchestrator.orchestrator import OrchestratorConfig
from asildrive.world.scenario import load_scenario

SCHEMA = "asildrive.faults/1"
PACE_AFTER_TICKS = 60  # a hang cell runs at real time until 3 s after the hang's window


@dataclasses.dataclass(frozen=True)
class FaultCell:
    """One cell: a fault on a scenario with a seed, in its own folder (picklable)."""

    scenario: str
    fault: str
    seed: int
    folder: Path
    policies: Path | None = None  # the RL strategy's checkpoints (checkpoint faults)
    hang_s: float = HANG_S
    agent_timeout_s: float = AGENT_TIMEOUT_S
    keep_trace: bool = False  # keep a passing cell's trace too (a failing one's is kept)

    @property
    def key(self) -> str:
        return f"{self.scenario}/{self.fault}"

    @property
    def spec(self) -> Fault:
        return FAULTS[self.fault]

    @property
    def start(self) -> int:
        return SCENARIOS[self.scenario].start_tick

    @property
    def end(self) -> int:
        return self.start + self.spec.duration_ticks


def build_driver(cell: FaultCell) -> tuple[Any, dict[str, Any]]:
    """The cell's driver (the stack with the fault wired in, timed) and what it was given."""
    fault, start = cell.spec, cell.start
    options: dict[str, Any] = {}
    agents = DEFAULT_AGENTS
    if fault.kind == "agent":
        agents = faulty_agents(DEFAULT_AGENTS, fault, start, cell.hang_s)
        if fault.mode == "hang":
            options = dict(orchestrator_options(cell.agent_timeout_s))
    policies = cell.policies if fault.strategy != "base" else None
    config = StackConfig(
        strategy=fault.strategy,
        policies=policies,
        orchestrator=OrchestratorConfig(agents=agents, **options),
    )
    driver: Any = StackDriver(config, name="stack")
    if fault.kind == "latency":
        driver = LatencySpikeDriver(driver, start, fault.latency_s)
    elif fault.kind == "checkpoint":
        driver = CheckpointFaultDriver(driver, start, fault.mode, cell.folder / "scratch")
    if fault.paced:
        driver = TimedDriver(driver, start, cell.end + PACE_AFTER_TICKS)
    else:
        driver = TimedDriver(driver)
    given = {"strategy": fault.strategy, "agent_timeout_s": options.get("agent_timeout_s")}
    return driver, given


def run_cell(cell: FaultCell) -> dict[str, Any]:
    """Drive one cell in this worker's world; its metrics (the trace read back)."""
    from asildrive.evaluation.campaign import _WORLD

    fault = cell.spec
    scenario = load_scenario(cell.scenario, cell.seed)
    if fault.kind == "sensor":
        scenario = with_sensor_faults(scenario, fault, cell.start)
    steps = max(scenario.steps, cell.end + RECOVERY_MARGIN_TICKS)
    driver, given = build_driver(cell)
    try:
        result = run_episode(
            _WORLD["world"], driver, None, scenario, cell.seed, out_dir=cell.folder, steps=steps
        )
    finally:
        _close(driver)
    trace = cell.folder / "trace.jsonl"
    records = [orjson.loads(line) for line in trace.read_bytes().splitlines()]
    metrics = cell_metrics(
        records,
        cell.start,
        cell.end,
        agent=fault.agent,
        reference=fault.kind == "none",
    )
    timing = _timing(records, driver.wall_ms, cell.start, cell.end)
    unmet = unmet_requirements(
        records,
        kind=fault.kind,
        agent=fault.agent,
        mode=fault.mode,
        start=cell.start,
        end=cell.end,
        safety_role=str(AgentName.SAFETY),
        step_wall_ms_max=timing["step_wall_ms_max_in_window"],
        tick_limit_ms=TICK_LIMIT_S * 1e3,
    )
    if unmet:
        cause = "; ".join(unmet)
        metrics["cause"] = f"{metrics['cause']} | {cause}" if metrics["cause"] else cause
        metrics["pass"] = False
    if metrics["pass"] and not cell.keep_trace:
        trace.unlink()
    s = result.summary
    return {
        "scenario": cell.scenario,
        "fault": cell.fault,
        "kind": fault.kind,
        "seed": cell.seed,
        "start_tick": cell.start,
        "end_tick": cell.end,
        "steps": steps,
        **given,
        **metrics,
        "outcome": s["outcome"],
        "distance_m": s["distance_m"],
        "crosswalk_yield_failures": s["crosswalk_yield_failures"],
        "unmet": unmet,
        **timing,
        **_observed(records, cell),
    }


def _close(driver: Any) -> None:
    """Stop the orchestrator's agent threads (a hung agent's is abandoned to finish alone)."""
    while hasattr(driver, "inner"):
        driver = driver.inner
    close = getattr(getattr(getattr(driver, "stack", None), "orchestrator", None), "close", None)
    if close is not None:
        close()


def _timing(records: list[dict], wall_ms: list[float], start: int, end: int) -> dict[str, Any]:
    """Wall time of the driver's step (whole stack) and the orchestrator's own latency, over
    the fault's window and over the episode."""
    window = wall_ms[start:end]
    latency = [r["decision"]["latency_ms"] or 0.0 for r in records if start <= r["tick"] < end]
    return {
        "step_wall_ms_max_in_window": round(max(window), 3) if window else None,
        "step_wall_ms_p99": round(percentile(sorted(wall_ms), 99), 3) if wall_ms else None,
        "decision_latency_ms_max_in_window": round(max(latency), 3) if latency else None,
    }


def _observed(records: list[dict], cell: FaultCell) -> dict[str, Any]:
    """What the stack showed of the fault: ticks with the agent marked failed, the first
    fallback note of the strategy, guard stops."""
    after = [r for r in records if r["tick"] >= cell.start]
    failed = sum(1 for r in after if cell.spec.agent in (r["decision"].get("failed_agents") or ()))
    notes = [n for r in after for n in r["command"].get("notes") or () if "PID" in n]
    guard = sum(1 for r in after if r["command"].get("source") == "guard")
    return {
        "failed_agent_ticks": failed,
        "fallback_note": notes[0] if notes else None,
        "guard_stops": guard,
    }


def cells_for(
    scenarios: list[str],
    faults: list[str],
    seed: int,
    out_dir: Path,
    policies: Path | None,
    keep_traces: bool = False,
) -> list[FaultCell]:
    """The cells, the paced (long) ones first so they overlap the rest."""
    cells = [
        FaultCell(s, f, seed, out_dir / "cells" / s / f, policies, keep_trace=keep_traces)
        for f in faults
        for s in scenarios
    ]
    return sorted(cells, key=lambda c: not c.spec.paced)


def run_suite(
    out_dir: Path,
    scenarios: list[str],
    faults: list[str],
    *,
    seed: int,
    where: Where,
    policies: Path | None = None,
    progress: bool = True,
    keep_traces: bool = False,
) -> list[dict[str, Any]]:
    """Every cell on ``where``; the cells in (fault, scenario) order, errors as such."""
    from asildrive.evaluation.campaign import start_worker
    from asildrive.evaluation.progress import BatchProgress

    cells = cells_for(scenarios, faults, seed, out_dir, policies, keep_traces)
    done: dict[str, dict[str, Any]] = {}
    with BatchProgress(len(cells), 0, progress, unit="cells") as bar:
        for outcome in where.run(cells, Worker(run_cell, start_worker, (None,)), bar.update):
            cell = outcome.job
            done[cell.key] = outcome.value if outcome.ok else _error(cell, outcome.error)
    return [done[f"{s}/{f}"] for f in faults for s in scenarios]


def _error(cell: FaultCell, error: str | None) -> dict[str, Any]:
    return {
        "scenario": cell.scenario,
        "fault": cell.fault,
        "kind": cell.spec.kind,
        "seed": cell.seed,
        "pass": False,
        "error": error,
        "cause": f"the cell's episode raised: {error}",
    }
