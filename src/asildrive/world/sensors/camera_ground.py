"""The road surface in the image: the :class:`StaticScene` ground texture sampled through the
ground homography, image pixel -> ego ground plane (fixed per camera) -> map (the ego pose) ->
texel, then wetted, lit and fogged.

Rows come in bands that pick a mip level by the pixel's lateral footprint and average ``k``
samples down the pixel's (long) depth footprint: thin markings far away fade instead of
flickering. Water darkens the dark asphalt more than paint; the light, the wet sheen and fog are
one multiply-add with the look's per-pixel maps.
"""

from __future__ import annotations

import dataclasses
import math

import cv2
import numpy as np

from asildrive.world.sensors.camera_geometry import CameraGeometry
from asildrive.world.sensors.camera_look import Look
from asildrive.world.sensors.scene import GRASS, GroundTexture

MAX_SAMPLES_PER_ROW = 16  # depth supersampling cap of one image row
DEPTH_STRIDE = 2.5  # [texels] largest spacing of the depth samples before a coarser level
WET_DARKENING = 0.5  # a wet road's dark asphalt loses up to this share of its brightness


@dataclasses.dataclass(frozen=True)
class Band:
    """Image rows sampled alike."""

    v0: int  # first image row
    rows: int
    level: int  # mip level sampled
    k: int  # samples per row
    pre: np.ndarray  # 3 x 3: band pixel (u, j, 1) -> ego ground (x, y, 1)


class GroundRenderer:
    """Draws the ground rows (from ``geometry.v_ground`` down) of a frame."""

    def __init__(self, geometry: CameraGeometry, texture: GroundTexture) -> None:
        self.geometry = geometry
        self.texture = texture
        self.bands = ground_bands(geometry, texture.m_per_px)

    def draw(self, img: np.ndarray, pose: np.ndarray, look: Look) -> None:
        """Writes the ground seen from ``pose`` (ego -> map) into the float32 image ``img``."""
        ground = self.sample(pose)
        if look.wet > 0.0:  # water darkens porous asphalt more than paint or stone
            k = WET_DARKENING * look.wet
            ground *= (1.0 - k) + (k / 255.0) * ground
        ground = ground * look.ground_mul + look.ground_add
        np.clip(ground, 0.0, 255.0, out=ground)
        img[self.geometry.v_ground :] = ground

    def sample(self, pose: np.ndarray) -> np.ndarray:
        """(Hg, W, 3) float32: the texture under the ground rows, unlit."""
        tex, width = self.texture, self.geometry.spec.width
        parts = []
        for band in self.bands:
            m = tex.map_to_texel(band.level) @ pose @ band.pre
            size = (width, band.rows * band.k)
            flags = cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP
            s = cv2.warpPerspective(tex.levels[band.level], m, size, flags=flags, borderValue=GRASS)
            if band.k > 1:
                s = s.reshape(band.rows, band.k, width, 3).sum(axis=1, dtype=np.uint16)
                parts.append(s.astype(np.float32) * (1.0 / band.k))
            else:
                parts.append(s.astype(np.float32))
        return np.concatenate(parts, axis=0)


def ground_bands(geometry: CameraGeometry, res: float) -> tuple[Band, ...]:
    """Row bands of the ground with their mip level and depth samples per row, for a texture
    of ``res`` metres per texel."""
    rows = [
        (v, *_row_sampling(geometry, v, res))
        for v in range(geometry.v_ground, geometry.spec.height)
    ]
    bands = []
    i = 0
    while i < len(rows):
        j = i
        while j + 1 < len(rows) and rows[j + 1][1:] == rows[i][1:]:
            j += 1
        v0, level, k = rows[i]
        n = j - i + 1
        s = np.array([[1.0, 0.0, 0.0], [0.0, 1.0 / k, v0 - 0.5 + 0.5 / k], [0.0, 0.0, 1.0]])
        bands.append(Band(v0, n, level, k, geometry.hg_inv @ s))
        i = j + 1
    return tuple(bands)


def _row_sampling(geometry: CameraGeometry, v: int, res: float) -> tuple[int, int]:
    """(mip level, depth samples) of image row ``v``."""
    centre = geometry.spec.width / 2.0
    near = geometry.ground_at(centre, v + 0.5)
    far = geometry.ground_at(centre, v - 0.5)
    side = geometry.ground_at(centre + 1.0, v)
    lateral = abs(side[1] - geometry.ground_at(centre, v)[1])
    depth = abs(far[0] - near[0]) if far[0] > 0 else 1e3
    level = int(np.clip(math.floor(math.log2(max(lateral / res, 1.0))), 0, 4))
    # depth samples may be up to DEPTH_STRIDE texels apart: coarser levels only far away
    spacing = depth / (res * MAX_SAMPLES_PER_ROW * DEPTH_STRIDE)
    level = max(level, int(np.clip(math.ceil(math.log2(max(spacing, 1.0))), 0, 4)))
    k = int(np.clip(math.ceil(depth / (res * 2**level)), 1, MAX_SAMPLES_PER_ROW))
    k = min(2 ** math.ceil(math.log2(k)), MAX_SAMPLES_PER_ROW)  # few bands: powers of 2
    return level, k
