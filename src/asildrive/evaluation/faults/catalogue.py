"""The fault catalogue and the suite's scenarios: what each fault injects, from which tick and for
how long, and where in each scenario it starts (a moment that matters: close to the hazard).

Every fault has a ``kind`` naming its injection mechanism (``inject.py``):

- ``sensor``: windows added to a copy of the scenario's ``faults:`` (the world reports them in
  ``Observation.faults``, perception acts on them), one or more ``SensorFault``s for
  ``duration_ticks`` ticks, at tick resolution;
- ``latency``: one late tick of ``latency_s``; the world goes on with the previous command for
  ``ceil(latency_s / 50 ms)`` ticks (the stack is busy), then the stack decides again;
- ``agent``: one agent of the orchestrator raises, returns a NaN target speed or hangs for
  ``hang_s`` (wall clock) from the fault's first tick;
- ``checkpoint``: the RL strategy's policy is corrupted at the start tick (weights overwritten
  with NaN in memory, or a hot reload from a truncated checkpoint file) and stays corrupt;
- ``none``: the reference run, nothing injected (its "fault" is a marker window at the start).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping

from asildrive.defaults import TICK_S
from asildrive.errors import UserError
from asildrive.messages import AgentName, SensorFault

DEADLINE_S = 0.050  # [s] the orchestrator's deadline (one tick at 20 Hz)
HANG_S = 10.0  # [s] how long a hanging agent sleeps (wall clock)
TICK_LIMIT_S = 2 * DEADLINE_S  # [s] a tick with a hung agent must still return within this
AGENT_TIMEOUT_S = 0.040  # [s] the orchestrator's agent timeout in the hang cells: the tick
# must return within 2 x the deadline (100 ms) with the hung agent marked failed
AGENT_FAULT_TICKS = 20  # an agent raises / returns NaN for 1 s
FROZEN_TICKS = 20  # frozen sensors and delayed data: 1 s
DROPOUT_TICKS = (1, 5, 20)  # 0.05 / 0.25 / 1.0 s
RECOVERY_LIMIT_S = 2.0  # normal driving again within 2 s of the fault's end (the goal)


class FaultSuiteError(UserError):
    """A fault-suite input a user can fix: unknown scenario or fault names, a bad --out."""


@dataclasses.dataclass(frozen=True)
class Fault:
    """One fault of the catalogue. ``duration_ticks`` is the fault's window in ticks from the
    start tick; the recovery clock starts at the first tick after it (see ``metrics.py``)."""

    name: str
    kind: str  # sensor | latency | agent | checkpoint | none
    what: str  # one line for the table and faults.json
    duration_ticks: int
    sensors: tuple[SensorFault, ...] = ()  # kind sensor
    latency_s: float = 0.0  # kind latency
    agent: str = ""  # kind agent: the agent's name
    mode: str = ""  # agent: raise | nan | hang; checkpoint: nan | truncated
    strategy: str = "base"  # the stack's control strategy in this cell

    @property
    def paced(self) -> bool:
        """Runs at wall-clock pace around the fault (a hang is measured in seconds)."""
        return self.kind == "agent" and self.mode == "hang"


def held_ticks(latency_s: float) -> int:
    """Ticks the world goes on with the previous command after a tick of ``latency_s``:
    ``ceil(latency / 50 ms)`` (a hair of float noise is not a tick more)."""
    return max(1, math.ceil(latency_s / TICK_S - 1e-9))


def _sensor_faults() -> list[Fault]:
    camera, lidar = SensorFault.CAMERA_DROPOUT, SensorFault.LIDAR_DROPOUT
    groups = (("camera", (camera,)), ("lidar", (lidar,)), ("both", (camera, lidar)))
    found = [
        Fault(
            f"{label}_dropout_{n}",
            "sensor",
            f"{' + '.join(s.value for s in sensors)} for {n} tick{'s' * (n > 1)} "
            f"({n * TICK_S:g} s)",
            n,
            sensors=sensors,
        )
        for label, sensors in groups
        for n in DROPOUT_TICKS
    ]
    for name, sensor in (
        ("camera_frozen", SensorFault.CAMERA_FROZEN),
        ("lidar_frozen", SensorFault.LIDAR_FROZEN),
        ("delayed_data", SensorFault.DELAYED_DATA),
    ):
        found.append(
            Fault(
                name,
                "sensor",
                f"{sensor.value} for {FROZEN_TICKS} ticks ({FROZEN_TICKS * TICK_S:g} s)",
                FROZEN_TICKS,
                sensors=(sensor,),
            )
        )
    return found


def _latency_faults() -> list[Fault]:
    found = []
    for factor in (2, 10):
        latency = factor * DEADLINE_S
        n = held_ticks(latency)
        found.append(
            Fault(
                f"latency_{factor}x",
                "latency",
                f"one tick {latency * 1e3:.0f} ms late ({factor}x the deadline): "
                f"previous command held {n} ticks",
                n,
                latency_s=latency,
            )
        )
    return found


_AGENTS = (AgentName.SAFETY, AgentName.SITUATION, AgentName.PLANNING, AgentName.BEHAVIOR)


def _agent_faults() -> list[Fault]:
    hang_ticks = round(HANG_S / TICK_S)
    found = []
    for agent in _AGENTS:
        name = str(agent)
        found += [
            Fault(
                f"{name}_raises",
                "agent",
                f"the {name} agent raises for {AGENT_FAULT_TICKS} ticks",
                AGENT_FAULT_TICKS,
                agent=name,
                mode="raise",
            ),
            Fault(
                f"{name}_nan",
                "agent",
                f"the {name} agent returns a NaN target speed for {AGENT_FAULT_TICKS} ticks",
                AGENT_FAULT_TICKS,
                agent=name,
                mode="nan",
            ),
            Fault(
                f"{name}_hangs",
                "agent",
                f"the {name} agent hangs for {HANG_S:g} s (wall clock, run at real time)",
                hang_ticks,
                agent=name,
                mode="hang",
            ),
        ]
    return found


def _checkpoint_faults() -> list[Fault]:
    return [
        Fault(
            "checkpoint_nan",
            "checkpoint",
            f"{CHECKPOINT_STRATEGY} strategy: the policy's weights become NaN mid-episode",
            1,
            mode="nan",
            strategy=CHECKPOINT_STRATEGY,
        ),
        Fault(
            "checkpoint_truncated",
            "checkpoint",
            f"{CHECKPOINT_STRATEGY} strategy: the policy hot-reloaded from a truncated checkpoint "
            "mid-episode",
            1,
            mode="truncated",
            strategy=CHECKPOINT_STRATEGY,
        ),
    ]


NO_FAULT = Fault("none", "none", "reference: nothing injected (base strategy)", 1)
CHECKPOINT_STRATEGY = "curve"  # the RL strategy that drives all four scenarios unfaulted (the
# shipped speed policy leaves the road in two of them: speed and hybrid would fail before the fault)
NO_FAULT_RL = Fault(
    f"none_{CHECKPOINT_STRATEGY}",
    "none",
    f"reference of the checkpoint faults: {CHECKPOINT_STRATEGY} strategy, nothing injected",
    1,
    strategy=CHECKPOINT_STRATEGY,
)

FAULTS: Mapping[str, Fault] = {
    f.name: f
    for f in (
        NO_FAULT,
        *_sensor_faults(),
        *_latency_faults(),
        *_agent_faults(),
        NO_FAULT_RL,
        *_checkpoint_faults(),
    )
}


@dataclasses.dataclass(frozen=True)
class SuiteScenario:
    """A shipped scenario of the suite and the tick its faults start at (and why there)."""

    name: str
    start_tick: int
    why: str


SCENARIOS: Mapping[str, SuiteScenario] = {
    s.name: s
    for s in (
        SuiteScenario(
            "lead_vehicle_emergency_brake",
            75,
            "0.25 s before the lead (15 m ahead) brakes at 7 m/s^2",
        ),
        SuiteScenario(
            "red_light_heavy_rain",
            165,
            "red light 7.8 m ahead at 13.5 km/h in hard rain, 0.5 s before the stack brakes",
        ),
        SuiteScenario(
            "pedestrian_crosswalk",
            318,
            "the pedestrian on the crosswalk 12 m ahead, just before the stack brakes for it",
        ),
        SuiteScenario(
            "following_in_storm",
            5,
            "8.5 m behind the lead at 25 km/h as the storm rolls in: the ego must brake now",
        ),
    )
}
DEFAULT_SEED = 1
RECOVERY_MARGIN_TICKS = 80  # the episode runs at least this long after the longest fault


def choose(names: str | None, valid: Mapping[str, object], what: str) -> list[str]:
    """Comma-separated names (None or empty: all), each one of ``valid``, in the given order."""
    if not names:
        return list(valid)
    chosen = [n.strip() for n in names.split(",") if n.strip()]
    unknown = [n for n in chosen if n not in valid]
    if unknown or not chosen:
        raise FaultSuiteError(
            f"unknown {what} {', '.join(map(repr, unknown)) or repr(names)} "
            f"(choose from: {', '.join(valid)})"
        )
    return list(dict.fromkeys(chosen))
