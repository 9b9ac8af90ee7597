"""CARLA's conventions to ours and back, each conversion in one place.

Frames. CARLA's world frame is left-handed (x forward/east, y right/south, z up; rotations in
degrees, yaw clockwise seen from above). Ours is the OpenDRIVE inertial frame of the map (x east,
y north, yaw in radians counter-clockwise from east), the frame the SUMO import of the same
``.xodr`` uses. So ``x = x_carla``, ``y = -y_carla``, ``yaw = -radians(yaw_carla)``; the
ego-frame sensor points likewise flip y (CARLA's sensor frame: x forward, y right, z up; ours:
y left).

Commands. Ours are CARLA's ``VehicleControl`` already (steer > 0 turns right, throttle and brake
in [0, 1]); the conversion only guards them: never NaN, an unknown pedal read as a full brake.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from asildrive.messages import ControlCommand
from asildrive.world.weather import Weather, preset, preset_names

# our 21 presets, each mapped by name to the 0.9.16 client's preset of the same name (the client
# has 23: Default and DustStorm have no counterpart in ours)
PRESET_NAMES = {name: name for name in preset_names()}
# the fields ours does not model, as every day preset of the 0.9.16 client has them (a blend
# built from our nine fields alone would get CARLA's constructor defaults, 0)
BLEND_OPTICS = {"fog_falloff": 0.1, "scattering_intensity": 1.0, "mie_scattering_scale": 0.03}
WEATHER_FIELDS = (
    "cloudiness",
    "precipitation",
    "precipitation_deposits",
    "wind_intensity",
    "sun_azimuth_angle",
    "sun_altitude_angle",
    "fog_density",
    "fog_distance",
    "wetness",
)


def pose_from_carla(x: float, y: float, yaw_deg: float) -> tuple[float, float, float]:
    """A CARLA location and yaw as our (x, y, yaw)."""
    return x, -y, -math.radians(yaw_deg)


def pose_to_carla(x: float, y: float, yaw: float) -> tuple[float, float, float]:
    """Our (x, y, yaw) as CARLA's (x, y, yaw in degrees)."""
    return x, -y, -math.degrees(yaw)


def transform_from_carla(transform: Any) -> tuple[float, float, float]:
    """A ``carla.Transform`` as our (x, y, yaw)."""
    loc, rot = transform.location, transform.rotation
    return pose_from_carla(loc.x, loc.y, rot.yaw)


def transform_to_carla(x: float, y: float, yaw: float, z: float = 0.5) -> Any:
    """Our pose as a ``carla.Transform`` (``z`` above the road, for spawning)."""
    import carla

    cx, cy, cyaw = pose_to_carla(x, y, yaw)
    return carla.Transform(carla.Location(x=cx, y=cy, z=z), carla.Rotation(yaw=cyaw))


def velocity_from_carla(vector: Any) -> tuple[float, float]:
    """A ``carla.Vector3D`` velocity as our (vx, vy) [m/s]."""
    return vector.x, -vector.y


def control_to_carla(command: ControlCommand) -> Any:
    """Our command as a ``carla.VehicleControl`` (the same convention; never NaN: an unknown
    pedal reads as a full brake, an unknown steer as straight)."""
    import carla

    def pedal(value: float, unknown: float) -> float:
        return min(max(value, 0.0), 1.0) if math.isfinite(value) else unknown

    brake = pedal(command.brake, 1.0)
    throttle = pedal(command.throttle, 0.0) if math.isfinite(command.brake) else 0.0
    steer = command.steer if math.isfinite(command.steer) else 0.0
    return carla.VehicleControl(
        throttle=throttle, steer=min(max(steer, -1.0), 1.0), brake=brake, hand_brake=False
    )


def control_from_carla(control: Any) -> ControlCommand:
    """A ``carla.VehicleControl`` as our command (for a recorded CARLA run)."""
    return ControlCommand(throttle=control.throttle, brake=control.brake, steer=control.steer)


def weather_to_carla(w: Weather) -> Any:
    """Our weather as ``carla.WeatherParameters``: a preset by its own name, a blend (a storm)
    field by field."""
    import carla

    if w.name in PRESET_NAMES:
        return getattr(carla.WeatherParameters, PRESET_NAMES[w.name])
    fields = {f: float(getattr(w, f)) for f in WEATHER_FIELDS}  # a blend: the presets' optics
    return carla.WeatherParameters(**fields, **BLEND_OPTICS)


def weather_from_carla(params: Any, name: str = "Custom") -> Weather:
    """``carla.WeatherParameters`` as our weather (its fields; CARLA's extras are dropped)."""
    return Weather(**{f: float(getattr(params, f)) for f in WEATHER_FIELDS}, name=name)


def preset_matches(name: str) -> bool:
    """Whether our preset and the client's preset of that name agree field by field."""
    import carla

    ours, theirs = preset(name), getattr(carla.WeatherParameters, PRESET_NAMES[name])
    return all(abs(getattr(ours, f) - getattr(theirs, f)) < 1e-3 for f in WEATHER_FIELDS)


def image_from_carla(raw: bytes | memoryview, width: int, height: int) -> np.ndarray:
    """A ``carla.Image.raw_data`` buffer (BGRA, row-major) as our RGB ``uint8`` image."""
    bgra = np.frombuffer(raw, dtype=np.uint8)
    if bgra.size != width * height * 4:
        raise ValueError(f"camera buffer of {bgra.size} bytes is not {width} x {height} BGRA")
    return bgra.reshape(height, width, 4)[:, :, 2::-1].copy()


def lidar_from_carla(raw: bytes | memoryview, mount: tuple[float, float, float]) -> np.ndarray:
    """A ``carla.LidarMeasurement.raw_data`` buffer (float32 x, y, z, intensity in the sensor's
    frame, y right) as our cloud: (N, 4) float32 in the ego frame (y left, origin on the ground
    under the centre; ``mount``: the sensor's x, y, z there)."""
    points = np.frombuffer(raw, dtype=np.float32)
    if points.size % 4:
        raise ValueError(f"LiDAR buffer of {points.size} floats is not a multiple of 4")
    cloud = points.reshape(-1, 4).copy()
    cloud[:, 1] *= -1.0
    cloud[:, :3] += np.asarray(mount, dtype=np.float32)
    return cloud
