"""The one tick loop: world -> perception -> driver -> command -> world, with the trace.

``asildrive run``, campaigns, benchmarks and the RL environments all drive episodes through
:class:`Episode`, whatever the driver (``drivers.base.Driver``: the stack or another policy),
so there is exactly one tick path to test and time.

Trace schema ``asildrive.trace/1`` (``trace.jsonl``, one JSON object per tick):
``v`` (schema version), ``tick``, ``t`` (s), ``perception`` (the PerceptionState), ``decision``
(the Decision: every recommendation with confidence and reasoning, fusion weights, veto,
emergency reasons, triggered and governing rules, safe state, watchdog, timing fields),
``command`` (ControlCommand), ``events`` (oracle events this tick), and for replay: ``ego``
(pose, size, speed, ``road_id``), ``actors`` (id, kind, pose, size, speed, parked, occluded,
perceived: whether perception reported it) within 80 m, ``lights`` (stop-line position and
``TrafficLightState``), ``path`` (the planned path ahead), ``weather``.
Non-finite numbers are written as ``null``. Timing fields (``latency_ms``,
``deadline_overrun``, ``overruns_total``) are the only ones that differ between two runs of the
same scenario and seed.
"""

from __future__ import annotations

import dataclasses
import math
import shutil
import statistics
from collections import Counter
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

import orjson

from asildrive.defaults import TICK_S
from asildrive.messages import (
    ControlCommand,
    DecidedBy,
    Decision,
    PerceptionState,
    Recommendation,
    RouteTurn,
    RouteView,
    Turn,
)
from asildrive.numeric import percentile
from asildrive.orchestrator.arbiter import emergency_kind
from asildrive.perception.factory import PerceptionOptions, make_perception
from asildrive.world import oracles
from asildrive.world.base import Event, EventKind, Observation, Simulator
from asildrive.world.scenario import Scenario
from asildrive.world.sensors.record import record_frame

if TYPE_CHECKING:
    from asildrive.drivers.base import Driver

TRACE_SCHEMA = 1

_LINE = orjson.OPT_SERIALIZE_NUMPY | orjson.OPT_APPEND_NEWLINE


class EpisodeMonitor(Protocol):
    """What ends an episode and judges it, when not the roaming rules (a route benchmark's
    Leaderboard criteria): ``update`` per tick (True: the episode is over), then ``summary``,
    whose keys are merged into the episode's summary."""

    def update(self, obs: Observation) -> bool: ...

    def summary(self) -> dict[str, Any]: ...


@dataclasses.dataclass
class EpisodeResult:
    summary: dict[str, Any]
    ticks: int


class TraceWriter:
    """``trace.jsonl``, one line per tick, through a 256 KiB buffer flushed every
    ``FLUSH_TICKS`` lines (one system call a second of simulated time rather than one every
    other tick, and a killed run loses at most that second); :meth:`close` flushes the rest."""

    FLUSH_TICKS = 20

    def __init__(self, path: Path) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        self._file = path.open("wb", buffering=1 << 18)
        self._lines = 0

    def write(self, record: dict[str, Any]) -> None:
        self._file.write(orjson.dumps(record, option=_LINE))
        self._lines += 1
        if self._lines % self.FLUSH_TICKS == 0:
            self._file.flush()

    def close(self) -> None:
        self._file.close()


RUN_SCHEMA = "asildrive.run/1"


def write_meta(out_dir: Path, world: Any, scenario: Scenario, seed: int, driver: Driver) -> None:
    """``meta.json``: what a replay needs besides the trace (the map files), and the driver."""
    files = world.map_files()
    if files.get("xodr"):  # a CARLA run keeps the server's map: replay and report need no server
        copy = out_dir / "map.xodr"
        if Path(files["xodr"]).resolve() != copy.resolve():
            shutil.copyfile(files["xodr"], copy)
        files = {**files, "xodr": str(copy.resolve())}
    meta = {
        "schema": RUN_SCHEMA,
        "scenario": scenario.name,
        "seed": seed,
        "strategy": driver.config.get("strategy"),
        "driver": driver.name,
        "driver_config": driver.config,
        "weather": scenario.weather,
        "trace_schema": TRACE_SCHEMA,
        **files,
    }
    (out_dir / "meta.json").write_bytes(orjson.dumps(meta, option=orjson.OPT_INDENT_2))


def tick_record(
    obs: Observation,
    state: PerceptionState,
    decision: Decision,
    command: ControlCommand,
    seen: tuple[str, ...] = (),
) -> dict[str, Any]:
    """One trace line (see the module docstring)."""
    seen_set = set(seen)
    e = obs.ego
    return {
        "v": TRACE_SCHEMA,
        "tick": obs.tick,
        "t": obs.time_s,
        "perception": state,
        "decision": decision,
        "command": command,
        "events": [{"kind": ev.kind, "detail": ev.detail, "other": ev.other} for ev in obs.events],
        "ego": {
            "x": e.x,
            "y": e.y,
            "yaw": e.yaw,
            "speed_mps": e.speed_mps,
            "length_m": e.length_m,
            "width_m": e.width_m,
            "road_id": e.road_id,
            "distance_m": e.distance_m,
            "steer": e.steer,
        },
        "actors": [
            {
                "id": a.id,
                "kind": a.kind,  # orjson writes an Enum as its value
                "x": a.x,
                "y": a.y,
                "yaw": a.yaw,
                "length_m": a.length_m,
                "width_m": a.width_m,
                "speed_mps": a.speed_mps,
                "parked": a.parked,
                "occluded": a.id in obs.occluded_ids,
                "perceived": a.id in seen_set,
            }
            for a in obs.actors
        ],
        "lights": [{"id": li.id, "x": li.x, "y": li.y, "state": li.state} for li in obs.lights],
        "path": obs.path,
        "weather": obs.weather.name,
    }


STANDING_MPS = 0.1  # [m/s] the ego slower than this stands (the Leaderboard's blocked speed)


class DecisionTally:
    """Where the speed goes: the ticks of an episode by what decided them, for the summary's
    ``decisions`` record (:meth:`summary`). Per tick a few Counter updates on tuple keys; the
    keys are spelt out once, at the end.

    A tick's reason: ``emergency:<kind>`` (the first emergency reason's
    :func:`~asildrive.orchestrator.arbiter.emergency_kind`), ``watchdog``,
    ``veto:<agent>[:rule <n>]`` (the governing rule, if any), ``fusion:rule <n>`` when a rule
    governs, else ``fusion:<the slowest agent>[:<its binding cap>]`` (the planning agent's
    ``binding`` metric: limit, curve, junction, following), and ``driver`` for a driver that is
    not the stack. The slowest agent is the one whose advice had the lowest target (a stop is
    0 km/h; on a tie the first in the Decision's order), failed agents left out. Speed lost:
    ``max(0, speed limit - ego speed)`` in km/h times the tick (km/h·s); standing: the ego
    below :data:`STANDING_MPS`. Short of the background: the mean speed of the background
    vehicles near the ego (:func:`~asildrive.world.oracles.background_speeds`, what the
    minimum-speed criterion compares with) minus the ego's, signed, on the ticks that have
    any (km/h·s); with the background's own total its sum over the reasons is one minus the
    pooled speed ratio."""

    __slots__ = (
        "background",
        "cascade",
        "lost",
        "reasons",
        "short",
        "slowest",
        "standing",
        "ticks",
    )

    def __init__(self) -> None:
        self.ticks = 0
        self.cascade: Counter = Counter()
        self.reasons: Counter = Counter()  # reason key (a tuple) -> ticks
        self.standing: Counter = Counter()
        self.lost: Counter = Counter()  # reason key -> km/h below the limit, summed over ticks
        self.slowest: Counter = Counter()
        self.short: Counter = Counter()  # reason key -> km/h short of the background, summed
        self.background = 0.0  # the background's mean speed [km/h], summed over the ticks

    def add(self, obs: Observation, decision: Decision) -> None:
        self.ticks += 1
        by = decision.decided_by
        self.cascade[by] += 1
        slowest = _slowest(decision)
        if slowest is not None:
            self.slowest[slowest.agent] += 1
        key: tuple[Any, ...]
        if by is DecidedBy.FUSION:
            rule = decision.governing_rule
            if rule is not None:
                key = ("fusion", rule)
            elif slowest is not None:
                key = ("fusion", slowest.agent, slowest.metrics.get("binding"))
            else:
                key = ("fusion",)
        elif by is DecidedBy.EMERGENCY:
            reasons = decision.emergency
            key = ("emergency", emergency_kind(reasons[0]) if reasons else "other")
        elif by is DecidedBy.VETO:
            veto = decision.veto
            key = ("veto", veto.agent if veto else None, decision.governing_rule)
        else:
            key = (by.value,)
        self.reasons[key] += 1
        v = obs.ego.speed_mps
        if v < STANDING_MPS:
            self.standing[key] += 1
        lost = obs.road.speed_limit_kmh - v * 3.6
        if lost > 0.0:
            self.lost[key] += lost
        background = oracles.background_speeds(obs)
        if background:
            mean_kmh = 3.6 * sum(background) / len(background)
            self.background += mean_kmh
            self.short[key] += mean_kmh - v * 3.6

    def summary(self) -> dict[str, Any]:
        """The ``decisions`` record: ``ticks``, ``standing_ticks``, ``by_cascade``,
        ``by_reason``, ``standing_by_reason``, ``speed_lost_kmh_s``, ``slowest_agent``,
        ``background_kmh_s``, ``short_of_background_kmh_s``; each breakdown largest first (then
        by name)."""
        names = {k: _reason_name(k) for k in self.reasons}
        return {
            "ticks": self.ticks,
            "standing_ticks": sum(self.standing.values()),
            "by_cascade": _ranked((by.value, n) for by, n in self.cascade.items()),
            "by_reason": _ranked((names[k], n) for k, n in self.reasons.items()),
            "standing_by_reason": _ranked((names[k], n) for k, n in self.standing.items()),
            "speed_lost_kmh_s": _ranked((names[k], v * TICK_S) for k, v in self.lost.items()),
            "slowest_agent": _ranked((str(a), n) for a, n in self.slowest.items()),
            "background_kmh_s": round(self.background * TICK_S, 3),
            "short_of_background_kmh_s": _ranked(
                (names[k], v * TICK_S) for k, v in self.short.items()
            ),
        }


def _slowest(decision: Decision) -> Recommendation | None:
    recs = decision.recommendations
    if decision.failed_agents:
        recs = tuple(r for r in recs if r.agent not in decision.failed_agents)
    return min(recs, key=_advised_kmh) if recs else None


def _advised_kmh(r: Recommendation) -> float:
    v = r.target_speed_kmh
    return 0.0 if r.stop or not math.isfinite(v) else max(v, 0.0)


def _reason_name(key: tuple[Any, ...]) -> str:
    """``("veto", "safety", 53)`` -> ``"veto:safety:rule 53"``; None parts left out."""
    return ":".join(f"rule {p}" if isinstance(p, int) else str(p) for p in key if p is not None)


def _ranked(items: Any) -> dict[str, Any]:
    """Summed by name, largest first, then by name (a float rounded to 0.001)."""
    total: Counter = Counter()
    for name, value in items:
        total[name] += value
    ranked = sorted(total.items(), key=lambda kv: (-kv[1], kv[0]))
    return {k: round(v, 3) if isinstance(v, float) else v for k, v in ranked}


@dataclasses.dataclass
class _Tally:
    events: list[Event] = dataclasses.field(default_factory=list)
    rules: Counter = dataclasses.field(default_factory=Counter)
    safe_states: Counter = dataclasses.field(default_factory=Counter)
    lane_errors: list[float] = dataclasses.field(default_factory=list)
    latencies: list[float] = dataclasses.field(default_factory=list)
    overruns: int = 0
    last_progress_tick: int = 0
    last_progress_m: float = 0.0
    decisions: DecisionTally | None = None  # the breakdown of ticks, where asked for

    def add(self, obs: Observation, decision: Decision) -> None:
        if self.decisions is not None:
            self.decisions.add(obs, decision)
        self.events += obs.events
        self.rules.update(decision.triggered_rules)
        self.safe_states[decision.safe_state.value] += 1
        self.lane_errors.append(abs(obs.lane.center_offset_m))
        self.latencies.append(decision.latency_ms)
        self.overruns += decision.deadline_overrun
        if obs.ego.distance_m - self.last_progress_m >= oracles.THRESHOLDS.blocked_progress_m:
            self.last_progress_tick, self.last_progress_m = obs.tick, obs.ego.distance_m

    def blocked(self, tick: int, dt: float) -> bool:
        return (tick - self.last_progress_tick) * dt >= oracles.THRESHOLDS.blocked_after_s


class Episode:
    """The tick loop as an object, so a caller can change the command between decide and act
    (the RL environments inject the policy's action there); ``run_episode`` drives it plainly.

    Any driver runs here (``drivers.base.Driver``: the stack or another policy). Per tick:
    ``decide()`` (perception state and route -> Decision, ControlCommand), then
    ``act(command, decision)`` (trace line, oracles, world step, next perception state).
    ``decisions``: tally the ticks by what decided them (:class:`DecisionTally`) into the
    summary's ``decisions``."""

    def __init__(
        self,
        world: Simulator,
        driver: Driver,
        perception: PerceptionOptions | None,
        scenario: Scenario,
        seed: int,
        *,
        out_dir: Path | None = None,
        steps: int | None = None,
        respawn: bool = False,
        trace: bool = True,
        monitor: EpisodeMonitor | None = None,
        decisions: bool = False,
    ) -> None:
        self.respawn = respawn
        self.monitor = monitor
        self.decisions = decisions
        self.world, self.driver, self.scenario, self.seed = world, driver, scenario, seed
        self.out_dir, self.trace = out_dir, trace
        self.limit = steps or scenario.steps
        self.perception_options = perception or PerceptionOptions()

    def reset(self) -> PerceptionState:
        self.perception = make_perception(self.perception_options, self.world, self.seed)
        self.driver.reset(self.seed)
        self.tally = _Tally(decisions=DecisionTally() if self.decisions else None)
        self.ticks = 0
        self.done = False
        traced = self.out_dir is not None and self.trace
        self.writer = TraceWriter(self.out_dir / "trace.jsonl") if traced else None
        if self.out_dir:
            self.out_dir.mkdir(parents=True, exist_ok=True)
            write_meta(self.out_dir, self.world, self.scenario, self.seed, self.driver)
        start = self.world.respawn if self.respawn else self.world.reset
        self.obs = start(self.scenario, self.seed)
        self.state = self.perception.perceive(self.obs)
        return self.state

    def decide(self) -> tuple[Decision, ControlCommand]:
        return self.driver.step(self.state, route_view(self.obs))

    def act(self, command: ControlCommand, decision: Decision) -> bool:
        """Record this tick and advance the world; True when the episode is over. A command out
        of range (a driver's bug) is replaced by a full stop before it reaches the world."""
        command = guarded(command)
        obs = self.obs
        self.ticks += 1
        self.tally.add(obs, decision)
        if self.writer:
            record = tick_record(obs, self.state, decision, command, self.perception.seen_ids)
            sensor = getattr(self.perception, "last_trace", None)
            if sensor is not None:
                record["sensor"] = sensor  # sensor mode: what each perception module measured
            self.writer.write(record)
        frame = getattr(self.perception, "last_frame", None)
        if self.out_dir and self.perception_options.record_sensors and frame is not None:
            record_frame(self.out_dir, frame)
        if self.monitor is not None:
            ended = self.monitor.update(obs)
        else:
            ended = bool({e.kind for e in obs.events} & oracles.ENDING) or self.tally.blocked(
                obs.tick, TICK_S
            )
        if ended or self.ticks >= self.limit:
            self.done = True
            return True
        self.obs = self.world.step(command, decision.turn)
        self.state = self.perception.perceive(self.obs)
        return False

    def finish(self) -> EpisodeResult:
        """Close the trace and write ``summary.json``."""
        if self.writer:
            self.writer.close()
            self.writer = None
        summary = summarize(
            self.scenario,
            self.seed,
            self.obs,
            self.tally,
            self.ticks,
            self.world,
            self.driver.config.get("strategy"),
            self.limit,
        )
        summary["perception"] = self.perception_options.mode
        if self.tally.decisions is not None:
            summary["decisions"] = self.tally.decisions.summary()
        if self.monitor is not None:
            summary.update(self.monitor.summary())
        if self.out_dir:
            (self.out_dir / "summary.json").write_bytes(
                orjson.dumps(summary, option=orjson.OPT_INDENT_2)
            )
        return EpisodeResult(summary, self.ticks)


def route_view(obs: Observation) -> RouteView:
    """The route ahead as a driver sees it: the world's route view, or (a backend without one)
    the next junction's turn and the planned path of the observation."""
    if obs.route.path:
        return obs.route
    turns = ()
    if obs.next_turn is not Turn.LANE_FOLLOW:
        turns = (RouteTurn(obs.next_turn, obs.intersection.distance_m),)
    return RouteView(turns, obs.path)


_FULL_STOP = ControlCommand(throttle=0.0, brake=1.0, steer=0.0, source="guard")


def guarded(command: ControlCommand) -> ControlCommand:
    """The command itself when it is finite and in range, else a full stop that says why."""
    if command.is_valid():
        return command
    return dataclasses.replace(
        _FULL_STOP, notes=(f"invalid command from {command.source}: full stop",)
    )


def run_episode(
    world: Simulator,
    driver: Driver,
    perception: PerceptionOptions | None,
    scenario: Scenario,
    seed: int,
    *,
    out_dir: Path | None = None,
    steps: int | None = None,
    trace: bool = True,
    monitor: EpisodeMonitor | None = None,
    decisions: bool = False,
) -> EpisodeResult:
    """Drive one episode; writes ``meta.json``, ``trace.jsonl`` (unless ``trace`` is off) and
    ``summary.json`` under ``out_dir``; ``decisions``: the summary's ``decisions`` record
    (:class:`DecisionTally`, a route benchmark's episodes)."""
    episode = Episode(
        world,
        driver,
        perception,
        scenario,
        seed,
        out_dir=out_dir,
        steps=steps,
        trace=trace,
        monitor=monitor,
        decisions=decisions,
    )
    episode.reset()
    try:
        done = False
        while not done:
            decision, command = episode.decide()
            done = episode.act(command, decision)
    finally:
        result = episode.finish()
    return result


def summarize(
    scenario: Scenario,
    seed: int,
    obs: Observation,
    tally: _Tally,
    ticks: int,
    world: Any,
    strategy: str | None,
    planned: int,
) -> dict[str, Any]:
    """The episode's summary (keys are a contract: see the README)."""
    events = tally.events
    kinds = Counter(e.kind for e in events)
    collisions = {
        k: kinds[getattr(EventKind, f"COLLISION_{k.upper()}")]
        for k in ("vehicle", "pedestrian", "cyclist", "static")
    }
    collisions["total"] = sum(collisions.values())
    distance = obs.ego.distance_m
    blocked = tally.blocked(obs.tick, TICK_S)
    completed = distance >= scenario.reference_distance_m(planned)
    outcome = oracles.outcome(events, distance, completed, blocked)
    score, completion, penalty = oracles.driving_score(
        events, distance, scenario.reference_distance_m(planned)
    )
    lat = sorted(tally.latencies)
    hazard = world.hazard_record()
    return {
        "scenario": scenario.name,
        "seed": seed,
        "strategy": strategy,
        "weather": scenario.weather,
        "outcome": outcome.value,
        "steps": ticks,
        "distance_m": round(distance, 3),
        "collisions": collisions,
        "red_light_violations": kinds[EventKind.RED_LIGHT],
        "stop_sign_violations": kinds[EventKind.STOP_SIGN],
        "crosswalk_yield_failures": kinds[EventKind.CROSSWALK_YIELD],
        "off_road": kinds[EventKind.OFF_ROAD],
        "lane_invasions": kinds[EventKind.LANE_INVASION],
        "mean_lane_error_m": round(statistics.fmean(tally.lane_errors), 4)
        if tally.lane_errors
        else 0.0,
        "rule_triggers": {str(k): v for k, v in sorted(tally.rules.items())},
        "safe_states": dict(sorted(tally.safe_states.items())),
        "deadline_overruns": tally.overruns,
        "tick_latency_ms": {"p50": percentile(lat, 50), "p99": percentile(lat, 99)},
        "driving_score": round(score, 4),
        "route_completion": round(completion, 4),
        "infraction_penalty": round(penalty, 4),
        "hazard": hazard,
    }
