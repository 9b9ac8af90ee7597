"""Light sources the camera sees: traffic-light heads (pole, housing, three lamps showing
``obs.lights``), the road users' head- and tail-lamps, and the ego's own low beams (their
ground illumination and their backscatter in fog and rain)."""

from __future__ import annotations

import dataclasses

import numpy as np

from asildrive.messages import ObjectClass, TrafficLightState
from asildrive.world.base import ActorState, Observation
from asildrive.world.sensors.camera_geometry import CameraGeometry, box_corners_3d
from asildrive.world.sensors.scene import LIGHT_HEAD_M, LIGHT_POLE_M, LightHead

LAMP_RADIUS_M = 0.11  # a traffic-light lamp
VEHICLE_LAMP_RADIUS_M = 0.08
HEADLAMP_X_M = 2.3  # ego low beams: ahead of the ego centre
LAMP_ON = {"r": (255, 36, 24), "y": (255, 186, 0), "g": (40, 255, 110)}
LAMP_OFF = (44, 40, 38)
LAMP_STATES = (TrafficLightState.RED, TrafficLightState.YELLOW, TrafficLightState.GREEN)  # "ryg"
HEADLAMP = (255, 246, 222)
TAIL_LAMP = (215, 24, 18)
POLE = (96.0, 98.0, 100.0)
HOUSING = (36.0, 38.0, 38.0)

# a lit lamp, for the glow: camera-frame point, colour, pixel radius
Source = tuple[np.ndarray, tuple[int, int, int], float]


@dataclasses.dataclass(frozen=True)
class Lamps:
    """Lamps of a frame (map frame), each belonging to one drawn item."""

    pos: np.ndarray  # (N, 3) map frame
    facing: np.ndarray  # (N, 3) map-frame direction it shines to
    color: np.ndarray  # (N, 3) float32
    on: np.ndarray  # (N,) bool
    radius_m: np.ndarray  # (N,)
    item: np.ndarray  # (N,) int


class TrafficLightHeads:
    """The scene's traffic-light heads, fixed: pole and housing boxes, lamp positions."""

    def __init__(self, heads: tuple[LightHead, ...]) -> None:
        self.heads = heads
        n = len(heads)
        x = np.array([h.x for h in heads]).reshape(n)
        y = np.array([h.y for h in heads]).reshape(n)
        yaw = np.array([h.yaw for h in heads]).reshape(n)
        d, w, h = LIGHT_HEAD_M
        top = LIGHT_POLE_M
        one = np.ones(n)
        pole = box_corners_3d(x, y, yaw, 0.14 * one, 0.14 * one, 0.0 * one, top * one)
        body = box_corners_3d(x, y, yaw, d * one, w * one, (top - h) * one, top * one)
        self.corners = np.stack((pole, body), axis=1).reshape(-1, 8, 3)  # (2 n, 8, 3)
        self.colors = np.tile(np.array([POLE, HOUSING], np.float32), (n, 1))
        c, s = np.cos(yaw), np.sin(yaw)
        z = top - 0.2 - 0.3 * np.arange(3)
        lx = x[:, None] + c[:, None] * (d / 2 + 0.01) + 0.0 * z
        ly = y[:, None] + s[:, None] * (d / 2 + 0.01) + 0.0 * z
        self.lamp_pos = np.stack((lx, ly, np.broadcast_to(z, lx.shape)), axis=-1).reshape(-1, 3)
        self.lamp_facing = np.repeat(np.column_stack((c, s, 0.0 * c)), 3, axis=0)
        self.xy = np.column_stack((x, y))

    def __len__(self) -> int:
        return len(self.heads)

    def frame_lamps(self, obs: Observation, vehicle_on: bool, head_item: np.ndarray) -> Lamps:
        """The lamps of ``obs``: its vehicles' (lit if ``vehicle_on``), then the heads' three
        each (the one ``obs.lights`` names lit), the heads being items ``head_item``."""
        states = {s.id: s.state for s in obs.lights}
        shown = [states.get(h.key) for h in self.heads]
        on = np.array([st is lamp for st in shown for lamp in LAMP_STATES], dtype=bool)
        lit = np.array([LAMP_ON[name] for _ in shown for name in "ryg"], np.float32).reshape(-1, 3)
        color = np.where(on[:, None], lit, np.array(LAMP_OFF, np.float32))
        vehicles = [(k, a) for k, a in enumerate(obs.actors) if a.kind is ObjectClass.VEHICLE]
        v_pos, v_face, v_col, v_item = vehicle_lamps(vehicles)
        return Lamps(
            np.concatenate((v_pos, self.lamp_pos)),
            np.concatenate((v_face, self.lamp_facing)),
            np.concatenate((v_col, color)).astype(np.float32),
            np.concatenate((np.full(len(v_pos), vehicle_on), on)),
            np.concatenate(
                (np.full(len(v_pos), VEHICLE_LAMP_RADIUS_M), np.full(len(on), LAMP_RADIUS_M))
            ),
            np.concatenate((v_item, np.repeat(head_item, 3))),
        )


def vehicle_lamps(vehicles: list[tuple[int, ActorState]]) -> tuple[np.ndarray, ...]:
    """Head- and tail-lamp positions, facings, colours and items of vehicles (4 each)."""
    if not vehicles:
        z = np.zeros((0, 3))
        return z, z, z.astype(np.float32), np.zeros(0, int)
    item = np.array([k for k, _ in vehicles])
    a = np.array([(v.x, v.y, v.yaw, v.length_m, v.width_m) for _, v in vehicles])
    c, s = np.cos(a[:, 2]), np.sin(a[:, 2])
    sign = np.array([1.0, 1.0, -1.0, -1.0])
    side = np.array([-1.0, 1.0, -1.0, 1.0])
    lx = np.outer(a[:, 3] / 2.0 + 0.02, sign)
    ly = np.outer(a[:, 4] / 2.0 - 0.3, side)
    px = a[:, :1] + c[:, None] * lx - s[:, None] * ly
    py = a[:, 1:2] + s[:, None] * lx + c[:, None] * ly
    pz = np.broadcast_to(np.array([0.7, 0.7, 0.85, 0.85]), px.shape)
    pos = np.stack((px, py, pz), axis=-1).reshape(-1, 3)
    face = np.stack((c[:, None] * sign, s[:, None] * sign, 0.0 * px), axis=-1).reshape(-1, 3)
    color = np.tile(np.array([HEADLAMP, HEADLAMP, TAIL_LAMP, TAIL_LAMP], np.float32), (len(a), 1))
    return pos, face, color, np.repeat(item, 4)


def headlight(x: np.ndarray | float, y: np.ndarray | float) -> np.ndarray:
    """Low-beam illumination (0..~1.3) of a ground point (ego frame)."""
    dx = np.maximum(np.asarray(x, dtype=float) - HEADLAMP_X_M, 0.05)
    r = np.hypot(dx, y)
    spread = np.exp(-((np.arctan2(np.abs(y), dx) / 0.42) ** 2))
    falloff = np.minimum((10.0 / r) ** 1.1, 1.3) / (1.0 + (r / 45.0) ** 4)
    return np.where(np.asarray(x) > HEADLAMP_X_M, spread * falloff, 0.0)


def beam_backscatter(geometry: CameraGeometry) -> np.ndarray:
    """(H, W) float32 in [0, 1]: where fog and rain scatter the low beams back into the
    image (the lower centre)."""
    h, w = geometry.spec.height, geometry.spec.width
    beam = np.zeros((h, w), np.float32)
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
    beam[:] = np.exp(
        -(((xx - w / 2) / (0.28 * w)) ** 2)
        - ((yy - (geometry.v_horizon + 0.25 * h)) / (0.22 * h)) ** 2
    )
    return beam
