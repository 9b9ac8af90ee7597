"""Effects on the drawn image: lamp glow (night, fog) and wet-road reflections of lamps, rain
streaks and lens droplets, sensor noise. Their random layers are drawn once per camera (fixed
seeds); a frame's generator only picks a layer and an offset into it."""

from __future__ import annotations

import functools
import math

import cv2
import numpy as np

from asildrive.world.sensors.camera_geometry import CameraGeometry
from asildrive.world.sensors.camera_lights import Source
from asildrive.world.sensors.camera_look import Look

LAYERS = 4  # precomputed rain / droplet layers
STREAK_ALPHA = 0.3  # opacity of a rain streak's core at precipitation 100


class Effects:
    """Glow, rain and noise of one camera."""

    def __init__(self, geometry: CameraGeometry, beam: np.ndarray) -> None:
        self.geometry = geometry
        self._beam = beam  # (H, W) low-beam backscatter (camera_lights.beam_backscatter)
        h, w = geometry.spec.height, geometry.spec.width
        rng = np.random.default_rng(11)
        self._noise = rng.normal(0.0, 1.0, size=(2 * h, 2 * w, 3)).astype(np.float32)
        self._drops = [droplets(h, w, rng) for _ in range(LAYERS)]

    @functools.lru_cache(maxsize=16)  # noqa: B019 - a handful of weathers per camera
    def _streaks(self, slant_deg: int) -> tuple[np.ndarray, ...]:
        rng = np.random.default_rng(13 + slant_deg)
        spec = self.geometry.spec
        return tuple(rain_layer(spec.height, spec.width, slant_deg, rng) for _ in range(LAYERS))

    def apply(
        self, img: np.ndarray, sources: list[Source], look: Look, gen: np.random.Generator
    ) -> np.ndarray:
        """The final uint8 image: ``img`` (uint8) with glow around ``sources``, rain, noise."""
        h, w = self.geometry.spec.height, self.geometry.spec.width
        f = img.astype(np.float32)
        if sources and (look.night > 0.3 or look.wet > 0.2 or look.beta_fog > 0.02):
            f += self._glow(sources, look)
        if look.rain > 0.02:
            self._rain(f, look, gen)
        oy, ox = int(gen.integers(h)), int(gen.integers(w))
        f += self._noise[oy : oy + h, ox : ox + w] * look.noise_sigma
        return np.clip(f, 0, 255).astype(np.uint8)

    def _rain(self, f: np.ndarray, look: Look, gen: np.random.Generator) -> None:
        """Rain streaks (lit by the sky and the low beams) and lens droplets, into ``f``."""
        h, w = self.geometry.spec.height, self.geometry.spec.width
        layers = self._streaks(round(8 + 25 * look.wind))
        layer = layers[int(gen.integers(LAYERS))]
        oy, ox = int(gen.integers(h)), int(gen.integers(w))
        alpha = layer[oy : oy + h, ox : ox + w, None] * (STREAK_ALPHA * look.rain)
        streak = 70.0 + 150.0 * look.ambient + 110.0 * look.night * self._beam[..., None]
        f += alpha * (streak - f)
        drops = self._drops[int(gen.integers(LAYERS))][..., None] * min(1.0, 1.3 * look.rain)
        blurred = cv2.blur(f, (9, 9)) * 1.04 + 4.0
        f += drops * (blurred - f)

    def _glow(self, sources: list[Source], look: Look) -> np.ndarray:
        """Halos of lit lamps (night, fog) and their streaky reflections on a wet road."""
        geo = self.geometry
        glow = np.zeros((geo.spec.height, geo.spec.width, 3), np.float32)
        halo = 0.5 * look.night + min(1.0, look.beta_fog * 10.0) * 0.4
        for p, color, radius in sources:
            u, v = geo.pixels(p[None])[0]
            col = np.asarray(color, np.float32)
            if halo > 0.05:
                r = max(round(radius * 3.0), 2)
                cv2.circle(glow, (int(u), int(v)), r, tuple(float(c) for c in col * halo), -1)
            if look.wet > 0.2:
                self._reflection(glow, p, col, radius, look)
        return cv2.GaussianBlur(glow, (0, 0), 1.6)

    def _reflection(
        self, glow: np.ndarray, p: np.ndarray, col: np.ndarray, radius: float, look: Look
    ) -> None:
        """The streak a wet road mirrors of the lamp at camera point ``p``, into ``glow``."""
        geo = self.geometry
        mirror = geo.cam_to_ego(p) * np.array([1.0, 1.0, -1.0])
        mu, mv = geo.pixels(geo.ego_to_cam(mirror)[None])[0]
        if geo.v_horizon < mv < geo.spec.height + 20:
            axes = (max(round(radius * 1.2), 1), max(round(radius * 8.0), 3))
            strength = look.wet * (0.25 + 0.5 * look.night)
            color = tuple(float(c) for c in col * strength)
            cv2.ellipse(glow, (int(mu), int(mv)), axes, 0, 0, 360, color, -1)


def rain_layer(h: int, w: int, slant_deg: int, rng: np.random.Generator) -> np.ndarray:
    """Streak alpha (2H, 2W) in [0, 1]: short slanted antialiased lines."""
    canvas = np.zeros((2 * h, 2 * w), np.uint8)
    n = int(0.012 * h * w)
    scale = w / 320.0
    a = math.radians(slant_deg)
    for _ in range(n):
        x, y = rng.uniform(0, 2 * w), rng.uniform(0, 2 * h)
        length = rng.uniform(10, 28) * scale
        x2, y2 = x + math.sin(a) * length, y + math.cos(a) * length
        level = int(rng.uniform(90, 255))
        cv2.line(
            canvas,
            (int(x * 4), int(y * 4)),
            (int(x2 * 4), int(y2 * 4)),
            level,
            1,
            cv2.LINE_AA,
            shift=2,
        )
    return cv2.GaussianBlur(canvas, (0, 0), 0.6).astype(np.float32) / 255.0


def droplets(h: int, w: int, rng: np.random.Generator) -> np.ndarray:
    """Lens-droplet mask (H, W) in [0, 1]: soft discs."""
    canvas = np.zeros((h, w), np.float32)
    scale = w / 320.0
    for _ in range(14):
        x, y = rng.uniform(0, w), rng.uniform(0, h)
        r = rng.uniform(3, 9) * scale
        cv2.circle(canvas, (int(x), int(y)), int(r), 1.0, -1)
    return cv2.GaussianBlur(canvas, (0, 0), 1.5 * scale)
