"""How each fault is injected, without touching the orchestrator or the world:

- sensor faults: :func:`with_sensor_faults` copies the scenario with ``faults:`` windows that
  cover exactly the fault's ticks (a window ``[start - 0.5 tick, ... + n ticks)`` so float time
  never adds or drops a tick);
- latency spikes: :class:`LatencySpikeDriver` wraps the driver; at the spike tick the stack is
  busy for ``held_ticks(latency)`` ticks, the wrapped driver is not called and the world goes on
  with the previous command (its Decision repeated, flagged late), then it decides again;
- agent faults: :func:`faulty_agents` wraps one :class:`AgentSpec` so the agent it builds
  delegates to the real one but raises, returns a NaN target speed or sleeps ``hang_s`` in its
  fault window (read from the state's timestamp);
- a corrupt checkpoint: :class:`CheckpointFaultDriver` corrupts the RL strategy's policies at
  the start tick (NaN weights in memory, or a hot reload from a truncated file);
- :class:`TimedDriver` measures every step's wall time and, for a hang, paces the ticks at
  20 Hz from the fault start until ``pace_until`` (a hang of 10 s is 10 s of driving).
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from asildrive.agents.base import Agent
from asildrive.agents.roster import AgentContext, AgentSpec
from asildrive.defaults import TICK_S
from asildrive.drivers.base import Driver
from asildrive.evaluation.faults.catalogue import Fault, held_ticks
from asildrive.messages import ControlCommand, Decision, PerceptionState, RouteView
from asildrive.world.scenario import FaultWindow, Scenario

# --- sensor faults: scenario windows ------------------------------------------------------


def tick_window(start_tick: int, ticks: int) -> tuple[float, float]:
    """(start_s, duration_s) of a window active at exactly ticks ``start .. start + ticks - 1``
    (the world's time at tick k is k x 50 ms)."""
    return (start_tick - 0.5) * TICK_S, ticks * TICK_S


def with_sensor_faults(scenario: Scenario, fault: Fault, start_tick: int) -> Scenario:
    """A copy of ``scenario`` with the fault's sensor windows added to its own."""
    start_s, duration_s = tick_window(start_tick, fault.duration_ticks)
    added = tuple(FaultWindow(s, start_s, duration_s) for s in fault.sensors)
    return dataclasses.replace(scenario, faults=scenario.faults + added)


# --- wrappers of the driver ---------------------------------------------------------------


class _Wrapper:
    """A driver around another: same name, its config plus the fault, its own tick count."""

    def __init__(self, inner: Driver, fault: str) -> None:
        self.inner = inner
        self.name = inner.name
        self.config: dict[str, Any] = {**inner.config, "fault": fault}
        self.tick = 0

    def reset(self, seed: int) -> None:
        self.inner.reset(seed)
        self.tick = 0


class LatencySpikeDriver(_Wrapper):
    """One late tick: at ``spike_tick`` the stack takes ``latency_s``; for ``held`` ticks
    (``ceil(latency / 50 ms)``) the world gets the previous command and the wrapped driver is
    not called; the late result is superseded, and the stack decides again on the tick after."""

    NOTE = "latency spike {ms:.0f} ms: stack busy, previous command held ({k}/{n})"

    def __init__(self, inner: Driver, spike_tick: int, latency_s: float) -> None:
        super().__init__(inner, f"latency {latency_s * 1e3:.0f} ms at tick {spike_tick}")
        self.spike_tick, self.latency_s = spike_tick, latency_s
        self.held = held_ticks(latency_s)
        self.calls = 0  # how often the wrapped driver was asked (the tests count them)
        self._last: tuple[Decision, ControlCommand] | None = None

    def reset(self, seed: int) -> None:
        super().reset(seed)
        self.calls, self._last = 0, None

    def busy(self, tick: int) -> bool:
        return self.spike_tick <= tick < self.spike_tick + self.held

    def step(self, state: PerceptionState, route: RouteView) -> tuple[Decision, ControlCommand]:
        tick, self.tick = self.tick, self.tick + 1
        if self.busy(tick) and self._last is not None:
            decision, command = self._last
            k = tick - self.spike_tick + 1
            late = dataclasses.replace(
                decision, latency_ms=self.latency_s * 1e3, deadline_overrun=True
            )
            note = self.NOTE.format(ms=self.latency_s * 1e3, k=k, n=self.held)
            return late, dataclasses.replace(command, notes=(*command.notes, note))
        self.calls += 1
        self._last = self.inner.step(state, route)
        return self._last


class CheckpointFaultDriver(_Wrapper):
    """Corrupts the RL strategy's policies at ``tick`` (``mode``: ``nan`` overwrites every
    weight in memory with NaN; ``truncated`` hot-reloads each policy from a truncated copy of
    its checkpoint written to ``scratch``). The strategy must fall back to PID with a note."""

    def __init__(self, inner: Any, tick: int, mode: str, scratch: Path) -> None:
        super().__init__(inner, f"corrupt checkpoint ({mode}) at tick {tick}")
        self.at, self.mode, self.scratch = tick, mode, scratch
        self.corrupted: list[str] = []

    def reset(self, seed: int) -> None:
        super().reset(seed)
        self.corrupted = []

    def step(self, state: PerceptionState, route: RouteView) -> tuple[Decision, ControlCommand]:
        if self.tick == self.at:
            self.corrupt()
        self.tick += 1
        return self.inner.step(state, route)

    def corrupt(self) -> None:
        strategy = self.inner.stack.strategy
        for controller in ("curve", "speed"):
            policy = getattr(strategy, f"{controller}_policy", None)
            if policy is None:
                continue
            if self.mode == "nan":
                for w in policy.weights:
                    w[...] = np.nan
            else:
                strategy.reload(controller, truncated_copy(strategy.sources[controller], self))
            self.corrupted.append(controller)

    @property
    def scratch_dir(self) -> Path:
        self.scratch.mkdir(parents=True, exist_ok=True)
        return self.scratch


def truncated_copy(path: Path, where: CheckpointFaultDriver) -> Path:
    """The first half of the checkpoint's bytes, as a file of its own."""
    data = Path(path).read_bytes()
    out = where.scratch_dir / f"truncated_{Path(path).parent.name}_{Path(path).name}"
    out.write_bytes(data[: len(data) // 2])
    return out


class TimedDriver(_Wrapper):
    """Measures each step's wall time (``wall_ms`` per tick) and paces ticks
    ``pace_from .. pace_until - 1`` at one per 50 ms of wall clock (real time)."""

    def __init__(self, inner: Driver, pace_from: int = -1, pace_until: int = -1) -> None:
        super().__init__(inner, inner.config.get("fault", "none"))
        self.config = dict(inner.config)
        self.pace_from, self.pace_until = pace_from, pace_until
        self.wall_ms: list[float] = []
        self._next = 0.0

    def reset(self, seed: int) -> None:
        super().reset(seed)
        self.wall_ms, self._next = [], 0.0

    def step(self, state: PerceptionState, route: RouteView) -> tuple[Decision, ControlCommand]:
        tick, self.tick = self.tick, self.tick + 1
        if self.pace_from <= tick < self.pace_until:
            now = time.perf_counter()
            if tick > self.pace_from and now < self._next:
                time.sleep(self._next - now)
            self._next = max(now, self._next) + TICK_S
        start = time.perf_counter()
        result = self.inner.step(state, route)
        self.wall_ms.append((time.perf_counter() - start) * 1e3)
        return result


# --- agent faults --------------------------------------------------------------------------


class InjectedAgentError(RuntimeError):
    """What a raising agent raises."""


@dataclasses.dataclass(frozen=True)
class FaultWindowS:
    """An agent's fault window on the state's clock (``timestamp_s``), tick-exact."""

    start_s: float
    duration_s: float

    def active(self, timestamp_s: float) -> bool:
        return self.start_s <= timestamp_s < self.start_s + self.duration_s


class FaultyAgent:
    """The real agent, but inside its window it raises (``raise``), returns a NaN target speed
    (``nan``) or sleeps ``hang_s`` once (``hang``, then answers). Everything else (the Safety
    role's ``assess`` / ``recommendation``, the ODD role's ``odd_status``) is the real agent's."""

    def __init__(self, inner: Agent, mode: str, window: FaultWindowS, hang_s: float) -> None:
        self.__dict__["_inner"] = inner
        self.__dict__.update(mode=mode, window=window, hang_s=hang_s, hung=False, faulted=0)

    # name and asil are set by AgentSpec.make: the real agent must carry them too
    def __setattr__(self, key: str, value: Any) -> None:
        if key in ("name", "asil"):
            setattr(self._inner, key, value)
        self.__dict__[key] = value

    def __getattr__(self, key: str) -> Any:
        return getattr(self.__dict__["_inner"], key)

    def reset(self) -> None:
        self._inner.reset()
        self.__dict__.update(hung=False, faulted=0)

    def _enter(self, state: PerceptionState) -> bool:
        """Called first in each of the agent's entry points: True inside the window."""
        if not self.window.active(state.timestamp_s):
            return False
        self.__dict__["faulted"] += 1
        if self.mode == "raise":
            raise InjectedAgentError(f"injected fault: the {self.name} agent raises")
        if self.mode == "hang" and not self.hung:
            self.__dict__["hung"] = True
            time.sleep(self.hang_s)
        return True

    def _nan(self, rec: Any) -> Any:
        return dataclasses.replace(rec, target_speed_kmh=math.nan) if self.mode == "nan" else rec

    def recommend(self, state: PerceptionState) -> Any:
        active = self._enter(state)
        rec = self._inner.recommend(state)
        return self._nan(rec) if active else rec

    def assess(self, state: PerceptionState, rules_state: PerceptionState | None = None) -> Any:
        if self.mode != "nan":
            self._enter(state)
        return self._inner.assess(state, rules_state=rules_state)

    def recommendation(self, state: PerceptionState, a: Any) -> Any:
        active = self.window.active(state.timestamp_s)
        if active and self.mode == "raise":
            raise InjectedAgentError(f"injected fault: the {self.name} agent raises")
        if active and self.mode == "nan":
            self.__dict__["faulted"] += 1
        rec = self._inner.recommendation(state, a)
        return self._nan(rec) if active else rec


@dataclasses.dataclass(frozen=True)
class FaultyBuild:
    """An AgentSpec's ``build`` that wraps the real builder's agent (picklable)."""

    build: Callable[[AgentContext], Agent]
    mode: str
    window: FaultWindowS
    hang_s: float

    def __call__(self, context: AgentContext) -> Agent:
        return FaultyAgent(self.build(context), self.mode, self.window, self.hang_s)  # type: ignore[return-value]


def faulty_agents(
    specs: tuple[AgentSpec, ...], fault: Fault, start_tick: int, hang_s: float
) -> tuple[AgentSpec, ...]:
    """``specs`` with the fault's agent wrapped; its window covers the fault's ticks."""
    start_s, duration_s = tick_window(start_tick, fault.duration_ticks)
    window = FaultWindowS(start_s, duration_s)
    names = [s.name for s in specs]
    if fault.agent not in names:
        raise ValueError(f"no agent {fault.agent!r} to fault (agents: {names})")
    return tuple(
        dataclasses.replace(s, build=FaultyBuild(s.build, fault.mode, window, hang_s))
        if s.name == fault.agent
        else s
        for s in specs
    )


def orchestrator_options(agent_timeout_s: float | None) -> Mapping[str, Any]:
    """``agent_timeout_s`` for the OrchestratorConfig where it has the field (the watchdog
    threads of the orchestrator), else nothing."""
    from asildrive.orchestrator.orchestrator import OrchestratorConfig

    fields = {f.name for f in dataclasses.fields(OrchestratorConfig)}
    if agent_timeout_s is None or "agent_timeout_s" not in fields:
        return {}
    return {"agent_timeout_s": agent_timeout_s}
