"""The forward camera: an RGB image of the embedded world, rendered with numpy and OpenCV.

One frame, in order, each step by one part (a module beside this one):

1. *Sky*: a vertical gradient from the weather (clear blue, overcast grey, night), hazed by fog
   (:mod:`.camera_look`, which holds every per-weather constant of a frame).
2. *Ground*: the :class:`StaticScene` texture sampled through the ground homography in bands of
   rows (mip level and depth supersampling per band), wetted, lit and fogged
   (:mod:`.camera_ground`; the projection and per-pixel maps: :mod:`.camera_geometry`).
3. *Buildings*: one ray per image column against the wall segments: the nearest wall gives the
   column's wall distance, the rows between its foot and top, a window pattern
   (:mod:`.camera_walls`).
4. *Road users and traffic lights*: 3D boxes projected and filled far-to-near, clipped at the
   near plane, hidden in the columns where a wall is nearer (:mod:`.camera_objects`); the lamps,
   the traffic-light heads and the ego's low beams are :mod:`.camera_lights`.
5. *Effects*: lamp glow and wet-road reflections of lamps at night, rain streaks and lens
   droplets, sensor noise (:mod:`.camera_effects`).

Deterministic: the same observation and seed give the same image.
"""

from __future__ import annotations

import numpy as np

from asildrive.world.base import Observation
from asildrive.world.sensors.camera_effects import Effects
from asildrive.world.sensors.camera_geometry import CameraGeometry, ego_to_map
from asildrive.world.sensors.camera_ground import GroundRenderer
from asildrive.world.sensors.camera_lights import TrafficLightHeads, beam_backscatter
from asildrive.world.sensors.camera_look import LookTable
from asildrive.world.sensors.camera_objects import ObjectRenderer
from asildrive.world.sensors.camera_walls import WallRenderer
from asildrive.world.sensors.scene import StaticScene
from asildrive.world.sensors.spec import CameraSpec


class CameraRenderer:
    """Renders :class:`CameraSpec` images of a :class:`StaticScene` plus an observation."""

    def __init__(self, scene: StaticScene, spec: CameraSpec | None = None) -> None:
        self.scene = scene
        self.spec = spec or CameraSpec()
        self.geometry = CameraGeometry(self.spec)
        beam = beam_backscatter(self.geometry)
        self.looks = LookTable(self.geometry, beam)
        self.ground = GroundRenderer(self.geometry, scene.ground)
        self.walls = WallRenderer(self.geometry, scene.walls)
        self.objects = ObjectRenderer(self.geometry, TrafficLightHeads(scene.lights))
        self.effects = Effects(self.geometry, beam)

    def render(self, obs: Observation, rng: int | np.random.Generator = 0) -> np.ndarray:
        """The RGB image (H, W, 3) uint8 of ``obs``; ``rng`` (a seed, mixed with the tick, or a
        generator) draws rain, droplets and noise."""
        gen = (
            rng if isinstance(rng, np.random.Generator) else np.random.default_rng((rng, obs.tick))
        )
        look = self.looks(obs.weather)
        pose = ego_to_map(obs.ego.x, obs.ego.y, obs.ego.yaw)
        img = look.sky.copy()
        self.ground.draw(img, pose, look)
        img = img.astype(np.uint8)
        wall_t = self.walls.draw(img, pose, obs.ego.yaw, look)
        sources = self.objects.draw(img, obs, pose, wall_t, look)
        return self.effects.apply(img, sources, look, gen)
