"""The driver slot (issue 12): a driver defined here, with no stack inside, runs an episode and
gets a trace, a summary, a replay frame and a report; a fifth agent added through the
orchestrator's config alone shows in the trace's fusion weights."""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path

import pytest

from asildrive.agents.roster import DEFAULT_AGENTS, AgentSpec
from asildrive.drivers import DRIVERS, StackConfig, StackDriver, driver_decision, make_driver
from asildrive.drivers.registry import UnknownDriverError
from asildrive.episode import Episode, guarded, run_episode
from asildrive.errors import UserError
from asildrive.messages import (
    AgentName,
    Asil,
    ControlCommand,
    DecidedBy,
    Decision,
    PerceptionState,
    Recommendation,
    RouteView,
)
from asildrive.orchestrator.orchestrator import OrchestratorConfig
from asildrive.world.scenario import load_scenario
from support import read_trace

STEPS = 80


class CruiseDriver:
    """A toy policy: hold 20 km/h, steer back to the lane centre, brake for anything 8 m ahead."""

    name = "cruise"

    def __init__(self) -> None:
        self.config = {"target_kmh": 20.0}
        self.ticks = 0
        self.routes: list[RouteView] = []

    def reset(self, seed: int) -> None:
        self.ticks = 0

    def step(self, state: PerceptionState, route: RouteView) -> tuple[Decision, ControlCommand]:
        self.ticks += 1
        self.routes.append(route)
        stop = state.front_distance_m < 8.0
        target = 0.0 if stop else self.config["target_kmh"]
        offset = state.lane.center_offset_m if math.isfinite(state.lane.center_offset_m) else 0.0
        decision = driver_decision(
            self.name,
            state,
            self.ticks,
            target_speed_kmh=target,
            stop=stop,
            reasoning=(f"cruise at {target:.0f} km/h", f"{len(route.turns)} turn(s) known"),
        )
        faster = state.ego_speed_kmh < target
        command = ControlCommand(
            throttle=0.4 if faster and not stop else 0.0,
            brake=1.0 if stop else 0.0,
            steer=max(-1.0, min(1.0, 0.3 * offset)),
            source=self.name,
        )
        return decision, command


def test_a_driver_without_the_stack_gets_trace_summary_replay_and_report(
    world, tmp_path: Path
) -> None:
    from asildrive.replay.render import FrameRenderer
    from asildrive.replay.run import load_run
    from asildrive.report import write_report

    folder = tmp_path / "cruise"
    scenario = load_scenario("random", 3)
    driver = CruiseDriver()
    summary = run_episode(world, driver, None, scenario, 3, out_dir=folder, steps=STEPS)
    summary = summary.summary
    assert summary["steps"] == STEPS and summary["strategy"] is None
    meta = json.loads((folder / "meta.json").read_text())
    assert meta["driver"] == "cruise" and meta["driver_config"] == {"target_kmh": 20.0}
    trace = read_trace(folder)
    assert len(trace) == STEPS
    d = trace[-1]["decision"]
    assert d["decided_by"] == "driver" and d["weights"] == []
    assert d["safe_state"] == "not_assessed" and d["odd_status"] == "not_assessed"
    advice = d["recommendations"][0]
    assert advice["agent"] == "cruise" and advice["asil"] == "QM"
    assert advice["reasoning"][0] == "cruise at 20 km/h"
    assert max(t["ego"]["speed_mps"] for t in trace) > 3.0  # it drove
    lengths = [sum(math.dist(a, b) for a, b in itertools.pairwise(r.path)) for r in driver.routes]
    assert min(lengths) >= 50.0  # the route path ahead, at least 50 m
    assert all(t.distance_m >= 0.0 for r in driver.routes for t in r.turns)
    assert any(r.turns for r in driver.routes)
    frame = FrameRenderer(load_run(folder), 400).render(STEPS // 2)
    assert frame.shape == (400, 400, 3) and frame.std() > 0
    html = write_report(folder).read_text()
    assert "cruise" in html


class Advisor:
    """A fifth agent: always suggests 12 km/h, fairly sure of it."""

    name = "advisor"
    asil = Asil.A

    def recommend(self, state: PerceptionState) -> Recommendation:
        return Recommendation(
            self.name, self.asil, 12.0, confidence=0.9, reasoning=("advisor: 12 km/h",)
        )

    def reset(self) -> None:
        pass


def test_a_fifth_agent_through_config_only_is_in_the_fusion_weights(world, tmp_path: Path) -> None:
    spec = AgentSpec("advisor", Asil.B, 0.5, lambda context: Advisor())
    config = StackConfig(orchestrator=OrchestratorConfig(agents=(*DEFAULT_AGENTS, spec)))
    driver = StackDriver(config)
    folder = tmp_path / "five"
    run_episode(world, driver, None, load_scenario("random", 2), 2, out_dir=folder, steps=30)
    trace = read_trace(folder)
    for line in trace:
        weights = {w["agent"]: w for w in line["decision"]["weights"]}
        assert list(weights) == ["safety", "situation", "planning", "behavior", "advisor"]
        advisor = weights["advisor"]
        assert advisor["base"] == 0.5 and advisor["asil_multiplier"] == 1.2  # the spec's ASIL
        assert advisor["weight"] == pytest.approx(0.5 * 1.2 * 0.9 * advisor["conflict_bonus"])
    recs = trace[-1]["decision"]["recommendations"]
    assert recs[-1]["agent"] == "advisor" and recs[-1]["asil"] == "B"
    assert driver.config["agents"][-1] == {"name": "advisor", "asil": "B", "base_weight": 0.5}


def test_the_fifth_agent_moves_the_fused_target() -> None:
    from asildrive.orchestrator.orchestrator import Orchestrator

    state = PerceptionState(timestamp_s=0.0, ego_speed_kmh=25.0, front_distance_m=100.0)
    four = Orchestrator().tick(state)
    spec = AgentSpec("advisor", Asil.A, 5.0, lambda context: Advisor())
    five = Orchestrator(OrchestratorConfig(agents=(*DEFAULT_AGENTS, spec))).tick(state)
    assert four.decided_by is DecidedBy.FUSION and five.decided_by is DecidedBy.FUSION
    assert five.target_speed_kmh < four.target_speed_kmh


def test_a_roster_without_the_safety_role_is_refused() -> None:
    from asildrive.orchestrator.orchestrator import Orchestrator

    without = tuple(s for s in DEFAULT_AGENTS if s.name != AgentName.SAFETY)
    with pytest.raises(ValueError, match="role"):
        Orchestrator(OrchestratorConfig(agents=without))


def test_rules_off_is_a_driver_config() -> None:
    driver = make_driver("stack_no_rules")
    driver.reset(1)
    assert driver.config["rules"] is False
    assert driver.stack.orchestrator.safety.engine.rules == ()
    on = make_driver("stack")
    on.reset(1)
    assert len(on.stack.orchestrator.safety.engine.rules) > 90


@pytest.mark.parametrize("strategy", ["curve", "speed", "hybrid"])
def test_the_benchmark_names_each_strategy_as_a_driver(strategy: str, tmp_path: Path) -> None:
    driver = make_driver(f"stack-{strategy}")  # the committed results/policies
    driver.reset(1)
    assert driver.config["strategy"] == strategy and driver.name == f"stack-{strategy}"
    assert not driver.stack.strategy.warnings  # it drives on its policies, not on PID
    with pytest.raises(UserError, match=f"stack-{strategy} needs its PPO policies"):
        make_driver(f"stack-{strategy}", policies=tmp_path)  # no policies there


def test_registry_names_the_choices() -> None:
    assert {"stack", "stack_no_rules"} <= set(DRIVERS)
    with pytest.raises(UnknownDriverError, match=r"unknown driver 'nope' \(choose from: stack"):
        make_driver("nope")


def test_the_episode_guards_a_drivers_bad_command() -> None:
    bad = ControlCommand(throttle=math.nan, brake=0.0, steer=3.0, source="cruise")
    safe = guarded(bad)
    assert safe.is_valid() and safe.brake == 1.0 and safe.throttle == 0.0
    assert "invalid command from cruise" in safe.notes[0]
    good = ControlCommand(throttle=0.2)
    assert guarded(good) is good


def test_same_seed_same_trace_for_the_stack_driver(world, tmp_path: Path) -> None:
    """One driver object across episodes: reset(seed) replays exactly."""
    driver = make_driver("stack")
    lines = []
    for k, seed in enumerate((4, 5, 4)):
        folder = tmp_path / f"e{k}"
        episode = Episode(world, driver, None, load_scenario("random", seed), seed, out_dir=folder)
        episode.limit = 40
        episode.reset()
        done = False
        while not done:
            done = episode.act(*reversed(episode.decide()))
        episode.finish()
        lines.append(
            [{**t, "decision": {**t["decision"], "latency_ms": 0}} for t in read_trace(folder)]
        )
    assert lines[0] == lines[2] and lines[0] != lines[1]
