"""Varied, seeded perception states for benchmarks and replay tests (not a world model)."""

from __future__ import annotations

import random

from asildrive.messages import (
    DetectedObject,
    Environment,
    IntersectionInfo,
    JunctionControl,
    JunctionExit,
    LaneGeometry,
    LaneRelation,
    ObjectClass,
    PerceptionState,
    RoadInfo,
    ScenarioCategory,
    SensorFault,
    SensorHealth,
    TrafficLightInfo,
    TrafficLightState,
    Turn,
    Visibility,
    WeatherTrend,
)

_PRESETS = ("ClearNoon", "WetNoon", "HardRainNoon", "SoftRainSunset", "ClearNight")


def _object(rng: random.Random) -> DetectedObject:
    return DetectedObject(
        kind=rng.choice(
            (
                ObjectClass.VEHICLE,
                ObjectClass.VEHICLE,
                ObjectClass.PEDESTRIAN,
                ObjectClass.CYCLIST,
                ObjectClass.STATIC,
            )
        ),
        confidence=rng.uniform(0.3, 1.0),
        distance_m=rng.uniform(1.0, 80.0),
        closing_speed_mps=rng.uniform(-5.0, 12.0),
        bearing_deg=rng.uniform(-90.0, 90.0),
        lane=rng.choice(list(LaneRelation)),
        on_crosswalk=rng.random() < 0.1,
        speed_mps=rng.uniform(0.0, 12.0),
        heading_deg=rng.uniform(-180.0, 180.0) if rng.random() < 0.7 else None,
    )


def _junction(rng: random.Random) -> IntersectionInfo:
    approaching = rng.random() < 0.4
    exits = tuple(
        JunctionExit(t, rng.uniform(20.0, 200.0))
        for t in (Turn.LEFT, Turn.STRAIGHT, Turn.RIGHT)
        if rng.random() < 0.7
    )
    return IntersectionInfo(
        at_intersection=rng.random() < 0.15,
        approaching=approaching,
        distance_m=rng.uniform(0.0, 60.0),
        control=rng.choice(list(JunctionControl)),
        crosswalk_ahead=rng.random() < 0.3,
        crosswalk_distance_m=rng.uniform(0.0, 60.0),
        exits=exits if approaching else (),
    )


def _environment(rng: random.Random) -> Environment:
    rain = rng.choice((0.0, 0.0, 30.0, 60.0, 90.0))
    return Environment(
        weather_preset=rng.choice(_PRESETS),
        precipitation=rain,
        fog_density=rng.choice((0.0, 0.0, 20.0, 60.0)),
        wetness=min(100.0, rain * 1.1),
        cloudiness=rng.uniform(0.0, 100.0),
        sun_altitude_deg=rng.uniform(-30.0, 80.0),
        is_night=rng.random() < 0.2,
        trend=rng.choice(list(WeatherTrend)),
    )


def random_state(rng: random.Random, timestamp_s: float) -> PerceptionState:
    """One state with everything the rules and agents read drawn at random."""
    return PerceptionState(
        timestamp_s=timestamp_s,
        ego_speed_kmh=rng.uniform(0.0, 50.0),
        objects=tuple(_object(rng) for _ in range(rng.randint(0, 12))),
        front_distance_m=rng.uniform(2.0, 100.0),
        front_left_distance_m=rng.uniform(2.0, 100.0),
        front_right_distance_m=rng.uniform(2.0, 100.0),
        lane=LaneGeometry(
            rng.gauss(0.0, 0.3),
            rng.uniform(-0.05, 0.05),
            rng.gauss(0.0, 0.05),
            rng.uniform(3.0, 3.8),
            rng.random() < 0.3,
            rng.uniform(0.4, 1.0),
        ),
        intersection=_junction(rng),
        traffic_light=TrafficLightInfo(rng.choice(list(TrafficLightState)), rng.uniform(0.0, 80.0)),
        environment=_environment(rng),
        visibility=Visibility(rng.uniform(20.0, 100.0), rng.random() < 0.8),
        road=RoadInfo(
            speed_limit_kmh=rng.choice((30.0, 30.0, 50.0)),
            traffic_density=rng.random(),
            scenario=rng.choice(list(ScenarioCategory)),
        ),
        sensors=SensorHealth(
            tuple(f for f in SensorFault if rng.random() < 0.05), rng.uniform(0.0, 0.6)
        ),
    )


def random_states(n: int, seed: int = 0, dt_s: float = 0.05) -> list[PerceptionState]:
    """``n`` states at consecutive timestamps, reproducible from ``seed``."""
    rng = random.Random(seed)
    return [random_state(rng, i * dt_s) for i in range(n)]
