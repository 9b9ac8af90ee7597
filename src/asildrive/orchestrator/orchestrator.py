"""One decision tick: input checks, the configured agents (the paper's four by default), then the
arbiter's cascade, within a deadline.

The cascade (paper 3.3): emergency checks -> watchdog minimal-risk stop -> ASIL-D/C veto ->
ASIL-weighted fusion, with the Safety agent's envelope and the watchdog's degradation applied
last. The tick's latency is measured from an injectable clock and compared with the deadline
(50 ms at 20 Hz). An overrun is always counted; it feeds the watchdog only when
``overrun_triggers_watchdog`` is set (real-time use), so simulated traces stay deterministic.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from typing import Any

from asildrive.agents.base import Agent, OddRole, SafetyAssessment, SafetyRole
from asildrive.agents.roster import DEFAULT_AGENTS, AgentContext, AgentSpec, check_roster
from asildrive.knowledge.engine import RuleEngine
from asildrive.messages import (
    AgentName,
    DecidedBy,
    Decision,
    DrivingMode,
    PerceptionState,
    Recommendation,
    SafeState,
    Turn,
    WatchdogState,
)
from asildrive.orchestrator.arbiter import (
    ArbiterConfig,
    Emergency,
    Fused,
    emergency_checks,
    find_veto,
    fuse,
)
from asildrive.orchestrator.validation import sanitize
from asildrive.orchestrator.watchdog import Watchdog


@dataclasses.dataclass(frozen=True)
class OrchestratorConfig:
    deadline_s: float = 0.050  # [s] one tick at 20 Hz
    watchdog_ticks: int = 10  # consecutive bad ticks before a minimal-risk stop (0.5 s)
    overrun_triggers_watchdog: bool = False  # True for real-time use
    watchdog_speed_factor: float = 0.5  # degraded: target <= factor x speed limit
    arbiter: ArbiterConfig = dataclasses.field(default_factory=ArbiterConfig)
    agents: tuple[AgentSpec, ...] = DEFAULT_AGENTS  # run in this order every tick
    safety_role: str = AgentName.SAFETY  # emergency checks, speed envelope, safe state
    odd_role: str = AgentName.SITUATION  # the decision's ODD status
    turn_role: str = AgentName.PLANNING  # the decision's turn


class Orchestrator:
    """Runs the configured agents every tick, then the arbiter's cascade; owns the watchdog and
    the tick counter."""

    def __init__(
        self,
        config: OrchestratorConfig | None = None,
        *,
        seed: int = 0,
        rules: RuleEngine | None = None,
        clock: Callable[[], float] = time.perf_counter,
    ) -> None:
        self.config = c = config or OrchestratorConfig()
        check_roster(c.agents, (c.safety_role, c.odd_role, c.turn_role))
        context = AgentContext(seed=seed, rules=rules)
        self.agents: tuple[Agent, ...] = tuple(spec.make(context) for spec in c.agents)
        by_name = {a.name: a for a in self.agents}
        self.safety: SafetyRole = by_name[c.safety_role]  # type: ignore[assignment]
        self.odd: OddRole = by_name[c.odd_role]  # type: ignore[assignment]
        names = [a.name for a in self.agents]
        self._safety_index, self._turn_index = names.index(c.safety_role), names.index(c.turn_role)
        self._arbiter = dataclasses.replace(
            c.arbiter, base_weights={s.name: s.base_weight for s in c.agents}
        )
        self.clock = clock
        self.watchdog = Watchdog(c.watchdog_ticks)
        self.reset()

    def reset(self) -> None:
        for agent in self.agents:
            agent.reset()
        self.watchdog.reset()
        self.tick_count = 0
        self.overruns_total = 0
        self._overrun_pending = False
        self._last_good: PerceptionState | None = None
        self._last_timestamp = -math.inf

    def tick(self, state: PerceptionState) -> Decision:
        """Decide for one perception state."""
        start = self.clock()
        clean, problems = self._checked(state)
        status = self.watchdog.update(bool(problems))
        assessment = self.safety.assess(clean, rules_state=state)
        safety = self.safety
        recs = tuple(
            safety.recommendation(clean, assessment) if a is safety else a.recommend(clean)
            for a in self.agents
        )
        emergencies = emergency_checks(clean, assessment, self._arbiter)
        decision = self._cascade(clean, assessment, recs, emergencies, status)
        return self._timed(decision, start, tuple(problems))

    def _checked(self, state: PerceptionState) -> tuple[PerceptionState, list[str]]:
        clean, problems = sanitize(state, self._last_good)
        ts = state.timestamp_s
        if ts == ts and ts <= self._last_timestamp:
            problems.append(f"stale input: timestamp {ts} not after {self._last_timestamp}")
        if self._overrun_pending and self.config.overrun_triggers_watchdog:
            problems.append("deadline overrun on the previous tick")
        if ts == ts and math.isfinite(ts):
            self._last_timestamp = max(self._last_timestamp, ts)
        if not problems:
            self._last_good = clean
        return clean, problems

    def _cascade(
        self,
        state: PerceptionState,
        safety: SafetyAssessment,
        recs: tuple[Recommendation, ...],
        emergencies: list[Emergency],
        status: WatchdogState,
    ) -> dict[str, Any]:
        """The Decision's fields (it is built once, in :meth:`_timed`)."""
        fused = fuse(recs, self._arbiter)
        veto = find_veto(recs, self._arbiter)
        base = self._base(state, safety, recs, fused, status)
        if emergencies:
            mode = max((e.mode for e in emergencies), key=lambda m: m.rank)
            emergency = tuple(e.reason for e in emergencies)
            return _stopped(base, mode, DecidedBy.EMERGENCY, emergency=emergency)
        if status is WatchdogState.MINIMAL_RISK:
            return _stopped(base, DrivingMode.MINIMAL_RISK, DecidedBy.WATCHDOG)
        if veto is not None:
            vetoing = next(r for r in recs if r.agent == veto.agent)
            return _stopped(base, vetoing.mode, DecidedBy.VETO, veto=veto)
        return base

    def _base(
        self,
        state: PerceptionState,
        safety: SafetyAssessment,
        recs: tuple[Recommendation, ...],
        fused: Fused,
        status: WatchdogState,
    ) -> dict[str, Any]:
        safety_rec = recs[self._safety_index]
        envelope = (
            safety.rules.speed_envelope_kmh if safety_rec.stop else safety_rec.target_speed_kmh
        )
        target = min(fused.target_speed_kmh, envelope)
        if status is WatchdogState.DEGRADED:
            target = min(target, self.config.watchdog_speed_factor * state.road.speed_limit_kmh)
        self.tick_count += 1
        governing = safety.rules.governing
        return dict(
            tick=self.tick_count,
            timestamp_s=state.timestamp_s,
            target_speed_kmh=max(target, 0.0),
            steering_offset_m=fused.steering_offset_m,
            stop=False,
            mode=fused.mode,
            turn=recs[self._turn_index].turn or Turn.LANE_FOLLOW,
            safe_state=_safe_state(safety, status),
            odd_status=self.odd.odd_status,
            decided_by=DecidedBy.FUSION,
            recommendations=recs,
            weights=fused.weights,
            conflicts=fused.conflicts,
            triggered_rules=safety.rules.rule_ids,
            governing_rule=None if governing is None else governing.rule_id,
            watchdog=status,
        )

    def _timed(self, fields: dict[str, Any], start: float, problems: tuple[str, ...]) -> Decision:
        latency = self.clock() - start
        overrun = latency > self.config.deadline_s
        self.overruns_total += overrun
        self._overrun_pending = overrun
        return Decision(
            **fields,
            input_problems=problems,
            latency_ms=latency * 1e3,
            deadline_overrun=overrun,
            overruns_total=self.overruns_total,
        )


_FLOOR = {
    WatchdogState.OK: SafeState.NORMAL,
    WatchdogState.DEGRADED: SafeState.DEGRADED,
    WatchdogState.MINIMAL_RISK: SafeState.MINIMAL_RISK,
}


def _safe_state(safety: SafetyAssessment, status: WatchdogState) -> SafeState:
    floor = _FLOOR[status]
    return max(safety.safe_state, floor, key=lambda s: s.rank)


def _stopped(
    base: dict[str, Any], mode: DrivingMode, by: DecidedBy, **extra: Any
) -> dict[str, Any]:
    return {**base, "target_speed_kmh": 0.0, "stop": True, "mode": mode, "decided_by": by, **extra}
