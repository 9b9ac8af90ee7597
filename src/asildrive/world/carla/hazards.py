"""The scenario hazards on a CARLA server, with the SUMO templates' parameters and rules.

Each hazard is placed relative to the ego's lane route (never by map ids) and made of CARLA's
own actors and controls:

- ``close_lead`` / ``lead_brake`` / ``cyclist_ahead`` / ``sensor_fault`` (with a lead): a car (or
  a bicycle) ``gap_m`` ahead of the ego's front bumper on its lane, driven by the Traffic
  Manager along the ego's route (``set_path``) at the ego's pace (at least 5 m/s; the cyclist at
  its ``speed_mps``); ``lead_brake`` takes it off the autopilot at ``at_s`` (once it moves at
  >= 4 m/s) and brakes it to a stop at ``decel_mps2``, then gives it back;
- ``red_light``: the light governing the ego turns red when the ego is ``trigger_m`` from the
  junction, for 20 s;
- ``pedestrian_crossing``: a walker at the kerb of the junction ahead steps across the ego's
  lane when the ego is ``trigger_m`` from it, at 1 m/s (Town02 has no crosswalks: it crosses at
  the junction's entry);
- ``blocked_lane``: roadworks barriers (``static.prop.streetbarrier``) ``gap_m`` ahead in the
  lane, removed after ``duration_s``.

``occluded_junction`` is a start choice only (the SUMO world picks a road buildings hide); on
CARLA it is the plain start. ``record()`` gives the summary's ``hazard`` as the SUMO hazards do.
"""

from __future__ import annotations

import math
from typing import Any

from asildrive.world.carla.convert import transform_from_carla, transform_to_carla
from asildrive.world.scenario import Scenario

LEAD_BLUEPRINT = "vehicle.tesla.model3"
BIKE_BLUEPRINT = "vehicle.diamondback.century"
WALKER_BLUEPRINT = "walker.pedestrian.0001"
BARRIER_BLUEPRINT = "static.prop.streetbarrier"
WALK_SPEED_MPS = 1.0
RED_S = 20.0
MOVING_MPS = 4.0
LEADS = ("close_lead", "lead_brake", "cyclist_ahead", "sensor_fault")


class CarlaHazard:
    """One scenario's hazard on the server (see the module docstring)."""

    def __init__(self, scenario: Scenario, world: Any) -> None:
        self.kind, self.params, self.scenario = (
            scenario.hazard,
            dict(scenario.hazard_params),
            scenario,
        )
        self.world = world  # the CarlaWorld
        self.actor: Any = None
        self.first_tick: int | None = None
        self.detail = ""
        self._brake_until: float | None = None
        self._triggered = False
        self._clears = self.params.get("duration_s", 1e4)  # the works cleared after this

    # --- setup -------------------------------------------------------------------------------

    def setup(self, start: Any) -> None:
        """Spawn what the hazard needs ahead of the ego's start waypoint ``start``."""
        gap = self.params.get("gap_m", self.params.get("lead_gap_m", 0.0))
        if self.kind in LEADS and gap > 0:
            self._lead(start, gap)
        elif self.kind == "blocked_lane":
            self._barrier(start, self.params["gap_m"])

    def _ahead(self, start: Any, distance_m: float) -> Any:
        """The waypoint ``distance_m`` ahead along the ego's route (its branches)."""
        return self.world.route.ahead(start, max(distance_m, 1.0) + 1.0)[-1]

    def _lead(self, start: Any, gap_m: float) -> None:
        w = self.world
        bike = self.kind == "cyclist_ahead"
        library = w.world.get_blueprint_library()
        blueprint = library.find(BIKE_BLUEPRINT if bike else LEAD_BLUEPRINT)
        front = w.ego.bounding_box.extent.x
        spot = self._ahead(start, front + gap_m + (1.0 if bike else 2.5))
        self.actor = w.session.spawn(
            blueprint, transform_to_carla(*transform_from_carla(spot.transform))
        )
        if self.actor is None:
            return
        tm = w.session.traffic_manager
        self.actor.set_autopilot(True, tm.get_port())
        speed = self.params["speed_mps"] if bike else max(self.scenario.ego_speed_kmh / 3.6, 5.0)
        tm.set_desired_speed(self.actor, speed * 3.6)
        tm.auto_lane_change(self.actor, False)
        path = [p.transform.location for p in w.route.ahead(spot, 300.0)[::10]]
        if path:
            tm.set_path(self.actor, path)

    def _barrier(self, start: Any, gap_m: float) -> None:
        w = self.world
        blueprint = w.world.get_blueprint_library().find(BARRIER_BLUEPRINT)
        spot = self._ahead(start, w.ego.bounding_box.extent.x + gap_m)
        pose = transform_from_carla(spot.transform)
        self.actor = w.session.spawn(
            blueprint, transform_to_carla(pose[0], pose[1], pose[2] + math.pi / 2, z=0.1)
        )

    # --- each tick ---------------------------------------------------------------------------

    def tick(self, time_s: float, distance_to_junction_m: float) -> None:
        if self.kind == "lead_brake":
            self._brake(time_s)
        elif self.kind == "red_light":
            if not self._triggered and distance_to_junction_m <= self.params["trigger_m"]:
                self._red()
            self._unfreeze(time_s)
        elif self.kind == "pedestrian_crossing":
            self._walk(distance_to_junction_m)
        elif self.kind == "blocked_lane" and self.actor is not None and time_s >= self._clears:
            self.actor.destroy()
            self.actor = None

    def _brake(self, time_s: float) -> None:
        import carla

        lead = self.actor
        if lead is None:
            return
        v = lead.get_velocity()
        speed = math.hypot(v.x, v.y)
        if self._brake_until is None and time_s >= self.params["at_s"] and speed >= MOVING_MPS:
            self._brake_until = time_s + speed / self.params["decel_mps2"] + 2.0
            lead.set_autopilot(False, self.world.session.traffic_manager.get_port())
            self.mark(f"lead braking from {speed:.1f} m/s")
        if self._brake_until is not None and time_s < self._brake_until:
            brake = min(self.params["decel_mps2"] / 8.0, 1.0)  # CARLA's full brake: about 8 m/s2
            lead.apply_control(carla.VehicleControl(throttle=0.0, brake=brake))
        elif self._brake_until is not None and not self._triggered:
            self._triggered = True
            lead.set_autopilot(True, self.world.session.traffic_manager.get_port())

    def _red(self) -> None:
        """The light of the ego's approach red, frozen (its group's cycle would turn it back)."""
        import carla

        light = self.world.light_ahead()
        if light is None:
            return
        light.set_state(carla.TrafficLightState.Red)
        light.freeze(True)
        self._red_light, self._red_until = light, self.world.time_s + RED_S
        self._triggered = True
        self.mark("the light of the ego's approach turned red")

    def _unfreeze(self, time_s: float) -> None:
        light = getattr(self, "_red_light", None)
        if light is not None and time_s >= self._red_until:
            light.freeze(False)
            self._red_light = None

    def _walk(self, distance_m: float) -> None:
        import carla

        w = self.world
        if self.actor is None and not self._triggered and distance_m <= self.params["trigger_m"]:
            self._triggered = True
            entry = w.route.entry_ahead(w.carla_map.get_waypoint(w.ego.get_transform().location))
            if entry is None:
                return
            x, y, yaw = transform_from_carla(entry.transform)
            side = entry.lane_width / 2.0 + 1.5  # the kerb on the ego's right
            kerb = (x + side * math.sin(yaw), y - side * math.cos(yaw), yaw + math.pi / 2)
            blueprint = w.world.get_blueprint_library().find(WALKER_BLUEPRINT)
            base = transform_to_carla(*kerb)
            base.location.z = entry.transform.location.z + 1.0
            self.actor = w.session.spawn(blueprint, base)
            self.mark(f"a walker steps out {distance_m:.0f} m before the junction")
        if self.actor is not None:
            heading = transform_from_carla(self.actor.get_transform())[2]
            dx, dy = math.cos(heading), math.sin(heading)
            direction = carla.Vector3D(x=dx, y=-dy, z=0.0)  # our frame to CARLA's
            self.actor.apply_control(carla.WalkerControl(direction=direction, speed=WALK_SPEED_MPS))

    def mark(self, detail: str) -> None:
        if self.first_tick is None:
            self.first_tick, self.detail = self.world.tick, detail

    def record(self) -> dict[str, Any]:
        return {
            "kind": self.kind,
            "present": self.first_tick is not None
            or (self.actor is not None and self.kind in LEADS),
            "first_tick": self.first_tick,
            "detail": self.detail or ("placed" if self.actor is not None else ""),
        }


def _above(transform: Any, lift_m: float, turn_deg: float = 0.0) -> Any:
    """A spawn transform ``lift_m`` above a waypoint's, turned by ``turn_deg`` (CARLA's)."""
    import carla

    loc, rot = transform.location, transform.rotation
    return carla.Transform(
        carla.Location(x=loc.x, y=loc.y, z=loc.z + lift_m),
        carla.Rotation(pitch=rot.pitch, yaw=rot.yaw + turn_deg, roll=rot.roll),
    )
