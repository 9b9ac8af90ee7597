"""One decision tick: input checks, the configured agents (the paper's four by default), then the
arbiter's cascade, within a deadline.

The cascade (paper 3.3): emergency checks -> watchdog minimal-risk stop -> ASIL-D/C veto ->
ASIL-weighted fusion, with the Safety agent's envelope, the agents' hard caps (the gap to the
lead) and the watchdog's degradation applied last. The tick's latency is measured from an
injectable clock and compared with the deadline (50 ms at 20 Hz). An overrun is always
counted; it feeds the watchdog only when ``overrun_triggers_watchdog`` is set (real-time use),
so simulated traces stay deterministic.

An agent that raises or gives non-finite advice is *failed* for the tick: its advice is left
out of fusion and named in ``Decision.failed_agents``; a failed Safety agent is a minimal-risk
stop. With ``agent_timeout_s`` set (real-time use) the agents run on worker threads and one that
has not answered in time is failed too, so a hung agent cannot hold the tick.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor
from concurrent.futures import wait as wait_futures
from typing import Any

from asildrive.agents.base import Agent, OddRole, SafetyAssessment, SafetyRole
from asildrive.agents.roster import DEFAULT_AGENTS, AgentContext, AgentSpec, check_roster
from asildrive.agents.safety import SafetyConfig, failed_assessment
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
    line_stop,
    stop_distance_m,
)
from asildrive.orchestrator.validation import sanitize
from asildrive.orchestrator.watchdog import Watchdog

STANDSTILL_TARGET_KMH = 0.5  # [km/h] a target this low is a stop for control (its standstill)


@dataclasses.dataclass(frozen=True)
class OrchestratorConfig:
    deadline_s: float = 0.050  # [s] one tick at 20 Hz
    watchdog_ticks: int = 10  # bad ticks (k) in the window before a minimal-risk stop ...
    watchdog_window: int = 20  # ... of the last n ticks (1 s)
    max_timestamp_jump_s: float = 1.0  # [s] a timestamp further ahead than this is bad
    overrun_triggers_watchdog: bool = False  # True for real-time use
    agent_timeout_s: float | None = None  # [s] real-time use: agents on threads, this long each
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
        self.watchdog = Watchdog(c.watchdog_ticks, c.watchdog_window)
        self._pool: ThreadPoolExecutor | None = None
        self._busy: dict[int, Future] = {}  # agent index -> an answer still being computed
        if c.agent_timeout_s is not None:
            if not c.agent_timeout_s > 0.0:
                raise ValueError("agent_timeout_s must be > 0")
            self._pool = ThreadPoolExecutor(len(self.agents), thread_name_prefix="agent")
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
        self._line_committed = False

    def tick(self, state: PerceptionState) -> Decision:
        """Decide for one perception state."""
        start = self.clock()
        clean, problems = self._checked(state)
        status = self.watchdog.update(bool(problems))
        # the rules read the raw numbers (an unknown one fires stop rules) and the objects at
        # their worst (an object with one bad number is still there)
        rules_state = state if clean.objects is state.objects else _with_objects(state, clean)
        assessment, recs, failed = self._split(clean, self._consult(clean, rules_state))
        committed = self._line_committed
        emergencies = emergency_checks(clean, assessment, self._arbiter, committed, state)
        decision = self._cascade(clean, assessment, recs, emergencies, status, failed)
        # a stop for a light's line stays committed to that line until the light changes
        self._line_committed = decision["stop"] and line_stop(
            clean, assessment, self._arbiter, committed
        )
        return self._timed(decision, start, tuple(problems))

    def _split(
        self, clean: PerceptionState, answers: list[Any]
    ) -> tuple[SafetyAssessment, tuple[Recommendation, ...], tuple[str, ...]]:
        """The Safety assessment (the physics' fallback when the Safety agent failed), every
        agent's advice (a placeholder for a failed one) and the names of the failed agents."""
        failed = tuple(
            self.agents[i].name for i, a in enumerate(answers) if isinstance(a, _Failure)
        )
        safety = answers[self._safety_index]
        if isinstance(safety, _Failure):
            config = getattr(self.safety, "config", SafetyConfig())
            assessment = failed_assessment(clean, config)
        else:
            assessment = safety[0]
        recs = tuple(
            a.placeholder if isinstance(a, _Failure) else (a[1] if i == self._safety_index else a)
            for i, a in enumerate(answers)
        )
        return assessment, recs, failed

    def _checked(self, state: PerceptionState) -> tuple[PerceptionState, list[str]]:
        clean, problems = sanitize(state, self._last_good)
        ts, last = state.timestamp_s, self._last_timestamp
        finite = isinstance(ts, (int, float)) and math.isfinite(ts)
        if finite and ts <= last:
            problems.append(f"stale input: timestamp {ts:g} not after {last:g}")
        elif finite and last > -math.inf and ts - last > self.config.max_timestamp_jump_s:
            jump = self.config.max_timestamp_jump_s
            problems.append(f"timestamp {ts:g} jumped more than {jump:g} s ahead of {last:g}")
        if self._overrun_pending and self.config.overrun_triggers_watchdog:
            problems.append("deadline overrun on the previous tick")
        if finite:
            # the previous tick's time, not the largest seen: one bad timestamp (far in the
            # future) costs two bad ticks, not every later one
            self._last_timestamp = ts
        if not problems:
            self._last_good = clean
        return clean, problems

    def _consult(self, clean: PerceptionState, rules_state: PerceptionState) -> list[Any]:
        """Every agent's answer (the Safety agent's: its assessment and advice), or a
        :class:`_Failure` for one that raised, gave non-finite advice or did not answer."""
        calls = [self._call(i, clean, rules_state) for i in range(len(self.agents))]
        if self._pool is None:  # the default: on this thread, deterministic
            return [_answer(agent, call) for agent, call in zip(self.agents, calls, strict=True)]
        return self._threaded(calls)

    def _call(self, i: int, clean: PerceptionState, rules_state: PerceptionState) -> Callable:
        agent = self.agents[i]
        if i != self._safety_index:
            return lambda: agent.recommend(clean)
        safety = self.safety

        def assess_and_advise() -> tuple[SafetyAssessment, Recommendation]:
            assessment = safety.assess(clean, rules_state=rules_state)
            return assessment, safety.recommendation(clean, assessment)

        return assess_and_advise

    def _threaded(self, calls: list[Callable]) -> list[Any]:
        assert self._pool is not None and self.config.agent_timeout_s is not None
        for i in [i for i, f in self._busy.items() if f.done()]:
            del self._busy[i]  # a hung agent that has returned: its late answer is dropped
        futures: dict[int, Future] = {}
        for i, call in enumerate(calls):
            if i not in self._busy:  # a hung agent is not asked again until it returns
                futures[i] = self._busy[i] = self._pool.submit(call)
        wait_futures(list(futures.values()), timeout=self.config.agent_timeout_s)
        answers: list[Any] = []
        for i, agent in enumerate(self.agents):
            future = futures.get(i)
            if future is None or not future.done():
                what = "still busy with an earlier tick" if future is None else "no answer"
                ms = self.config.agent_timeout_s * 1e3
                answers.append(_Failure.of(agent, f"{what} within {ms:.0f} ms"))
                continue
            del self._busy[i]
            answers.append(_answer(agent, future.result))
        return answers

    def close(self) -> None:
        """Stop the worker threads (``agent_timeout_s``); a hung agent's thread is abandoned."""
        if self._pool is not None:
            self._pool.shutdown(wait=False, cancel_futures=True)

    def _cascade(
        self,
        state: PerceptionState,
        safety: SafetyAssessment,
        recs: tuple[Recommendation, ...],
        emergencies: list[Emergency],
        status: WatchdogState,
        failed: tuple[str, ...],
    ) -> dict[str, Any]:
        """The Decision's fields (it is built once, in :meth:`_timed`)."""
        live = tuple(r for r in recs if r.agent not in failed)
        fused = fuse(live or recs, self._arbiter)
        veto = find_veto(live, self._arbiter)
        base = self._base(state, safety, recs, live, fused, status)
        base["failed_agents"] = failed
        fields = base
        if emergencies:
            mode = max((e.mode for e in emergencies), key=lambda m: m.rank)
            emergency = tuple(e.reason for e in emergencies)
            fields = _stopped(base, mode, DecidedBy.EMERGENCY, emergency=emergency)
        elif status is WatchdogState.MINIMAL_RISK or self.safety.name in failed:
            fields = _stopped(base, DrivingMode.MINIMAL_RISK, DecidedBy.WATCHDOG)
        elif veto is not None:
            vetoing = next(r for r in recs if r.agent == veto.agent)
            fields = _stopped(base, vetoing.mode, DecidedBy.VETO, veto=veto)
        if fields["stop"] or fields["target_speed_kmh"] <= STANDSTILL_TARGET_KMH:
            # where to stand still: only a stop (or a target of 0) needs it
            committed = self._line_committed
            fields["stop_distance_m"] = stop_distance_m(state, safety, self._arbiter, committed)
        return fields

    def _base(
        self,
        state: PerceptionState,
        safety: SafetyAssessment,
        recs: tuple[Recommendation, ...],
        live: tuple[Recommendation, ...],
        fused: Fused,
        status: WatchdogState,
    ) -> dict[str, Any]:
        safety_rec = recs[self._safety_index]
        envelope = (
            safety.rules.speed_envelope_kmh if safety_rec.stop else safety_rec.target_speed_kmh
        )
        caps = [r.speed_cap_kmh for r in live if r.speed_cap_kmh is not None]
        target = min(fused.target_speed_kmh, envelope, *caps)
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


@dataclasses.dataclass(frozen=True, slots=True)
class _Failure:
    """An agent that failed this tick, and the advice that stands in for it in the trace
    (confidence 0, left out of fusion)."""

    placeholder: Recommendation

    @classmethod
    def of(cls, agent: Agent, reason: str) -> _Failure:
        return cls(
            Recommendation(
                agent=agent.name,
                asil=agent.asil,
                target_speed_kmh=0.0,
                confidence=0.0,
                reasoning=(f"failed: {reason}",),
            )
        )


def _answer(agent: Agent, call: Callable[[], Any]) -> Any:
    """``call()``'s answer, or a :class:`_Failure` if it raised or its advice is not usable."""
    try:
        answer = call()
    except Exception as exc:  # an agent must not take the tick down with it
        return _Failure.of(agent, f"raised {type(exc).__name__}: {exc}"[:200])
    rec = answer[1] if isinstance(answer, tuple) else answer
    problem = _unusable(rec)
    return answer if problem is None else _Failure.of(agent, problem)


_INF = math.inf


def _unusable(rec: object) -> str | None:
    """Why an agent's advice cannot be fused (None: it can). The common case is one chained
    comparison (False for NaN); the message is built only for advice that fails it."""
    if type(rec) is Recommendation:
        try:
            cap = rec.speed_cap_kmh
            if (
                0.0 <= rec.confidence <= 1.0
                and -_INF < rec.steering_offset_m < _INF
                and (rec.stop or -_INF < rec.target_speed_kmh < _INF)
                and (cap is None or -_INF < cap < _INF)
            ):
                return None
        except TypeError:
            pass
    return _why_unusable(rec)


def _why_unusable(rec: object) -> str:
    if not isinstance(rec, Recommendation):
        return f"returned {type(rec).__name__}, not a Recommendation"
    numbers = {
        "confidence": rec.confidence,
        "steering_offset_m": rec.steering_offset_m,
        **({} if rec.stop else {"target_speed_kmh": rec.target_speed_kmh}),
        **({} if rec.speed_cap_kmh is None else {"speed_cap_kmh": rec.speed_cap_kmh}),
    }
    for name, value in numbers.items():
        if not isinstance(value, (int, float)) or not math.isfinite(value):
            return f"non-finite {name} {value!r}"[:200]
    return f"confidence {rec.confidence!r} outside [0, 1]"


def _with_objects(state: PerceptionState, clean: PerceptionState) -> PerceptionState:
    return dataclasses.replace(state, objects=clean.objects)


def _stopped(
    base: dict[str, Any], mode: DrivingMode, by: DecidedBy, **extra: Any
) -> dict[str, Any]:
    return {**base, "target_speed_kmh": 0.0, "stop": True, "mode": mode, "decided_by": by, **extra}
