"""The parameter space of a scenario template: what the fuzzer may change, within which range,
and the template's own value (the default shrinking goes back to).

A parameter vector is a flat ``{name: value}`` mapping; every template has:

- ``seed``: the episode's seed. The embedded world draws from it the ego's start edge (where a
  hazard does not pick it), the traffic's spawns and routes, and every light's starting point
  in its cycle (``spawn.shuffle_signals``): the world has no separate light-phase setting, so
  the seed is the spawn and light-phase parameter;
- ``ego.speed_kmh``: the ego's initial speed;
- ``hazard.<key>``: each parameter of the template's hazard (:data:`~asildrive.world.scenario.
  HAZARDS`): timing ``at_s``, triggers ``trigger_m``, gaps, speeds, deceleration;
- ``weather``: a preset (the template's storm, if any, is kept as it is);
- ``traffic.<kind>``: vehicles, pedestrians, cyclists, parked cars;
- ``faultK.kind``, ``faultK.start_s``, ``faultK.duration_s``: sensor fault windows (``none``:
  no window), as many slots as the template has windows, at least :data:`FAULT_SLOTS`.

:func:`scenario_document` turns a template and a vector into a scenario YAML mapping, valid for
``asildrive run --scenario FILE`` (it is parsed back with the same checks).

Every vector the space makes is *survivable* (:meth:`Space.repair`): a start that no driver can
survive, the ego spawned closer to the hazard ahead than it can stop behind it on a wet road
with 0.5 s to react (or a lead braking harder than the ego can, too close), is no finding, so
the ego's initial speed is capped to what the gap allows.
"""

from __future__ import annotations

import dataclasses
import math
import random
from collections.abc import Mapping, Sequence
from typing import Any

from asildrive.agents.safety import SafetyConfig, full_brake_decel_mps2
from asildrive.defaults import CYCLIST_MAX_SPEED_MPS, TICK_S
from asildrive.messages import SensorFault
from asildrive.world.scenario import Scenario, _scenario, load_scenario
from asildrive.world.weather import preset_names

FAULT_SLOTS = 2  # fault windows every template may get (more if the template has more)
SEED_RANGE = (0, 9999)
NO_FAULT = "none"
FAULT_KINDS = (NO_FAULT, *(f.value for f in SensorFault))
TRAFFIC_RANGES = {
    "vehicles": (0, 60),
    "pedestrians": (0, 80),
    "cyclists": (0, 10),
    "parked": (0, 12),
}
# hazard parameter ranges, by (hazard kind, key) and then by key alone
HAZARD_RANGES: dict[tuple[str, str] | str, tuple[float, float]] = {
    ("lead_brake", "gap_m"): (8.0, 40.0),
    ("cyclist_ahead", "gap_m"): (8.0, 50.0),
    ("close_lead", "gap_m"): (4.0, 25.0),
    ("blocked_lane", "gap_m"): (15.0, 80.0),
    ("red_light", "trigger_m"): (10.0, 100.0),
    ("pedestrian_crossing", "trigger_m"): (5.0, 60.0),
    ("occluded_junction", "trigger_m"): (10.0, 80.0),
    ("sensor_fault", "duration_s"): (1.0, 15.0),
    # a cyclist faster than its SUMO type's 5.5 m/s cannot depart: the episode fails to start
    ("cyclist_ahead", "speed_mps"): (1.0, CYCLIST_MAX_SPEED_MPS),
    "at_s": (0.5, 15.0),
    "decel_mps2": (2.0, 10.0),
    "speed_mps": (0.0, 8.0),
    "lead_gap_m": (0.0, 40.0),
}
FIXED_HAZARD_KEYS = {("blocked_lane", "duration_s")}  # the works never clear in a template
# survivable starts: full braking on a fully wet road, a reaction time and a margin
SURVIVABLE_DECEL_MPS2 = full_brake_decel_mps2(100.0, SafetyConfig())
SURVIVABLE_REACTION_S = 0.5  # [s] a tick, the perception's latency, the actuator
SURVIVABLE_MARGIN_M = 2.0  # [m] left at standstill
SPEED_RANGE = (0.0, 50.0)
FAULT_DURATION_RANGE = (0.5, 10.0)


@dataclasses.dataclass(frozen=True)
class Param:
    """One mutable parameter: ``kind`` int, float or choice; its range or choices; default."""

    name: str
    kind: str
    default: Any
    lo: float = 0.0
    hi: float = 0.0
    choices: tuple[str, ...] = ()

    def contains(self, value: Any) -> bool:
        if self.kind == "choice":
            return value in self.choices
        if self.kind == "int" and (isinstance(value, bool) or not isinstance(value, int)):
            return False
        return isinstance(value, (int, float)) and self.lo <= value <= self.hi

    def uniform(self, rng: random.Random) -> Any:
        if self.kind == "choice":
            return rng.choice(self.choices)
        if self.kind == "int":
            return rng.randint(int(self.lo), int(self.hi))
        return round(rng.uniform(self.lo, self.hi), 2)

    def mutate(self, value: Any, rng: random.Random, sigma: float = 0.15) -> Any:
        """A step from ``value``: Gaussian (``sigma`` x the range) within the range, or another
        choice."""
        if self.kind == "choice":
            others = [c for c in self.choices if c != value]
            return rng.choice(others) if others else value
        step = rng.gauss(0.0, sigma * (self.hi - self.lo))
        moved = min(max(value + step, self.lo), self.hi)
        if self.kind == "int":
            moved = round(moved)
            if moved == value:  # an integer step of at least one
                moved = int(min(max(value + (1 if step >= 0 else -1), self.lo), self.hi))
            return moved
        return round(moved, 2)

    def toward(self, value: Any) -> Any:
        """Halfway from ``value`` back to the default (a choice: the default)."""
        if self.kind == "choice":
            return self.default
        mid = (value + self.default) / 2.0
        return round(mid) if self.kind == "int" else round(mid, 2)


@dataclasses.dataclass(frozen=True)
class Space:
    """The parameters of one template, in a fixed order."""

    template: str
    scenario: Scenario
    params: tuple[Param, ...]

    def __getitem__(self, name: str) -> Param:
        for p in self.params:
            if p.name == name:
                return p
        raise KeyError(name)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.params)

    def defaults(self) -> dict[str, Any]:
        return {p.name: p.default for p in self.params}

    def uniform(self, rng: random.Random) -> dict[str, Any]:
        return self.repair({p.name: p.uniform(rng) for p in self.params})

    def repair(self, vector: Mapping[str, Any]) -> dict[str, Any]:
        """``vector`` with the ego's initial speed capped to a survivable start (see the module
        docstring); unchanged where it already is one."""
        out = dict(vector)
        hazard = self.scenario.hazard
        params = {k: out.get(f"hazard.{k}", v) for k, v in self.scenario.hazard_params.items()}
        cap = survivable_speed_kmh(hazard, params)
        if cap is not None and out["ego.speed_kmh"] > cap:
            out["ego.speed_kmh"] = math.floor(cap * 100.0) / 100.0
        return out

    def contains(self, vector: Mapping[str, Any]) -> bool:
        return set(vector) == set(self.names) and all(
            p.contains(vector[p.name]) for p in self.params
        )

    def mutate(
        self, vector: Mapping[str, Any], rng: random.Random, reseed: float = 0.3, genes: int = 3
    ) -> dict[str, Any]:
        """A child of ``vector``: the seed redrawn with probability ``reseed`` (another spawn
        and junction for the same settings), and 1..``genes`` other parameters mutated."""
        child = dict(vector)
        if rng.random() < reseed:
            child["seed"] = self["seed"].uniform(rng)
        others = [p for p in self.params if p.name != "seed"]
        for p in rng.sample(others, rng.randint(1, min(genes, len(others)))):
            child[p.name] = p.mutate(child[p.name], rng)
        return self.repair(child)

    def changed(self, vector: Mapping[str, Any]) -> list[str]:
        """The parameters of ``vector`` that differ from the template's, in space order."""
        return [p.name for p in self.params if vector[p.name] != p.default]


def survivable_speed_kmh(hazard: str, params: Mapping[str, Any]) -> float | None:
    """The highest initial ego speed from which the hazard ahead can be survived (None: the
    hazard puts nothing ahead at the start). A standing obstacle or a cyclist: stop behind it
    (closing speed); a lead at the ego's pace that brakes at ``decel_mps2``: brake as it does."""
    a, t, margin = SURVIVABLE_DECEL_MPS2, SURVIVABLE_REACTION_S, SURVIVABLE_MARGIN_M
    if hazard == "blocked_lane":
        return 3.6 * _stop_speed(params["gap_m"] - margin, a, t)
    if hazard == "cyclist_ahead":
        return 3.6 * (params["speed_mps"] + _stop_speed(params["gap_m"] - margin, a, t))
    if hazard == "lead_brake":
        # v t + v^2 (1/2a - 1/2a_lead) <= gap - margin (the lead's braking distance helps)
        k = max(0.0, 1.0 / (2.0 * a) - 1.0 / (2.0 * max(params["decel_mps2"], 1e-3)))
        room = max(params["gap_m"] - margin, 0.0)
        v = room / t if k == 0.0 else (-t + math.sqrt(t * t + 4.0 * k * room)) / (2.0 * k)
        return 3.6 * v
    return None


def _stop_speed(room_m: float, decel_mps2: float, reaction_s: float) -> float:
    """The speed from which ``v t + v^2 / 2a`` fits in ``room_m``."""
    room = max(room_m, 0.0)
    at = decel_mps2 * reaction_s
    return -at + math.sqrt(at * at + 2.0 * decel_mps2 * room)


def _range(key: tuple[str, str], default: float) -> tuple[float, float]:
    lo, hi = HAZARD_RANGES.get(key) or HAZARD_RANGES.get(key[1]) or (0.0, max(2.0 * default, 1.0))
    return min(lo, default), max(hi, default)


def template_space(template: str, steps: int | None = None) -> Space:
    """The space of a shipped template (or a scenario file); ``steps`` caps its length."""
    sc = load_scenario(template, 0)
    if steps is not None:
        sc = dataclasses.replace(sc, steps=min(sc.steps, steps))
    duration = sc.steps * TICK_S
    params = [
        Param("seed", "int", 0, *SEED_RANGE),
        Param("ego.speed_kmh", "float", sc.ego_speed_kmh, *_span(SPEED_RANGE, sc.ego_speed_kmh)),
    ]
    for key, value in sc.hazard_params.items():
        if (sc.hazard, key) in FIXED_HAZARD_KEYS:
            continue
        params.append(Param(f"hazard.{key}", "float", value, *_range((sc.hazard, key), value)))
    weathers = tuple(preset_names())
    weather = sc.weather if sc.weather in weathers else weathers[0]
    params.append(Param("weather", "choice", weather, choices=weathers))
    for kind, (lo, hi) in TRAFFIC_RANGES.items():
        value = getattr(sc.traffic, kind)
        params.append(Param(f"traffic.{kind}", "int", value, *_span((lo, hi), value)))
    for k in range(max(FAULT_SLOTS, len(sc.faults))):
        window = sc.faults[k] if k < len(sc.faults) else None
        kind = window.fault.value if window else NO_FAULT
        start = window.start_s if window else 0.0
        length = window.duration_s if window else 5.0
        params += [
            Param(f"fault{k}.kind", "choice", kind, choices=FAULT_KINDS),
            Param(f"fault{k}.start_s", "float", start, *_span((0.0, duration), start)),
            Param(f"fault{k}.duration_s", "float", length, *_span(FAULT_DURATION_RANGE, length)),
        ]
    return Space(template, sc, tuple(params))


def _span(bounds: tuple[float, float], default: float) -> tuple[float, float]:
    return min(bounds[0], default), max(bounds[1], default)


def scenario_document(
    space: Space, vector: Mapping[str, Any], name: str | None = None, description: str = ""
) -> dict[str, Any]:
    """The scenario YAML mapping of ``vector`` on ``space``'s template (without the seed,
    which ``asildrive run --seed`` gives)."""
    sc = space.scenario
    doc: dict[str, Any] = {
        "name": name or sc.name,
        "description": description or sc.description,
        "weather": vector["weather"],
    }
    if sc.storm is not None:
        doc["storm"] = dataclasses.asdict(sc.storm)
    doc["traffic"] = {k: int(vector[f"traffic.{k}"]) for k in TRAFFIC_RANGES}
    ego: dict[str, Any] = {"speed_kmh": _num(vector["ego.speed_kmh"])}
    if sc.start_edge is not None:
        ego["start_edge"] = sc.start_edge
    if sc.route:
        ego["route"] = list(sc.route)
    doc["ego"] = ego
    doc["steps"] = sc.steps
    if sc.hazard != "none":
        hazard: dict[str, Any] = {"kind": sc.hazard}
        for key, value in sc.hazard_params.items():
            hazard[key] = _num(vector.get(f"hazard.{key}", value))
        doc["hazard"] = hazard
    faults = []
    k = 0
    while f"fault{k}.kind" in vector:
        if vector[f"fault{k}.kind"] != NO_FAULT:
            faults.append(
                {
                    "fault": vector[f"fault{k}.kind"],
                    "start_s": _num(vector[f"fault{k}.start_s"]),
                    "duration_s": _num(vector[f"fault{k}.duration_s"]),
                }
            )
        k += 1
    if faults:
        doc["faults"] = faults
    doc["category"] = sc.category.value
    if sc.target_distance_m:
        doc["target_distance_m"] = sc.target_distance_m
    return doc


def _num(value: float) -> float | int:
    value = float(value)
    return int(value) if math.isfinite(value) and value.is_integer() else value


def build_scenario(space: Space, vector: Mapping[str, Any]) -> Scenario:
    """The scenario of ``vector``, checked as a scenario file would be."""
    return _scenario(scenario_document(space, vector), f"fuzz:{space.template}")


def spaces(templates: Sequence[str], steps: int | None = None) -> dict[str, Space]:
    return {t: template_space(t, steps) for t in templates}
