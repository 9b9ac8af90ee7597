"""A scenario as one seed resolves it on a SUMO network (what ``scenario export`` writes), and
a pose located on the network (what ``scenario import`` reads)."""

from __future__ import annotations

import math
from typing import Any

from asildrive.world.geometry import point_along
from asildrive.world.scenario import ACTOR_BOXES, ResolvedActor, ResolvedScenario, Scenario
from asildrive.world.sumo.spawn import ego_start_s

CAR_BOX, BIKE_BOX = ACTOR_BOXES["car"], ACTOR_BOXES["bicycle"]
WALKER_BOX, OBSTACLE_BOX = ACTOR_BOXES["pedestrian"], ACTOR_BOXES["obstacle"]
LEADS = ("lead_brake", "close_lead", "sensor_fault")


def resolve(world: Any, scenario: Scenario) -> ResolvedScenario:
    """After ``world.reset(scenario, seed)``: the start the template drew, its weather and where
    its actors are (box centres), from the hazard's own rules."""
    net, hazard = world.network, world.hazard
    start = world.route.current
    lane = net.lane_shape(net.driving_lane(start))
    front = ego_start_s(net, start)
    ego = world.track.ego.params

    def at(s: float) -> tuple[float, float, float]:
        return point_along(lane, s)

    kind, p = scenario.hazard, scenario.hazard_params
    actors: list[ResolvedActor] = []
    signals: tuple[str, ...] = ()
    if kind in LEADS and p.get("gap_m", p.get("lead_gap_m", 0.0)) > 0:
        gap = p.get("gap_m", p.get("lead_gap_m", 0.0))
        speed = max(scenario.ego_speed_kmh / 3.6, 5.0)
        actors.append(
            ResolvedActor("lead", "car", at(front + gap + CAR_BOX[0] / 2), CAR_BOX, speed)
        )
    elif kind == "cyclist_ahead":
        pose = at(front + p["gap_m"] + BIKE_BOX[0] / 2)
        actors.append(ResolvedActor("cyclist", "bicycle", pose, BIKE_BOX, p["speed_mps"]))
    elif kind == "pedestrian_crossing" and getattr(hazard, "crossing", None) is not None:
        (x1, y1), (x2, y2) = hazard.crossing.shape[0], hazard.crossing.shape[-1]
        yaw = math.atan2(y2 - y1, x2 - x1)
        actors.append(
            ResolvedActor(
                "pedestrian", "pedestrian", (x1, y1, yaw), WALKER_BOX, None, (x2, y2, yaw)
            )
        )
    elif kind == "blocked_lane":
        o = hazard.obstacle
        actors.append(ResolvedActor("obstacle", "obstacle", (o.x, o.y, o.yaw), OBSTACLE_BOX, None))
    elif kind == "red_light":
        signals = tuple(
            sorted({f"{x.tls_id}_{x.link_index}" for x in net.exits(start) if x.tls_id})
        )
    return ResolvedScenario(
        scenario=scenario,
        start_edge=start,
        ego_pose=at(front - ego.length_m / 2),
        ego_box=(ego.length_m, ego.width_m, 1.5),
        weather=world.weather.keyframes[0][1].name,  # "random" as drawn
        junction_pose=at(net.edge_length(start)),
        bounds=tuple(net.net.getBoundary()),
        actors=tuple(actors),
        signals=signals,
    )
