"""Traffic-light colour from the image: colour classification inside a detected light's box.

The lit lamp is the brightest saturated blob of the head. Inside the box (shrunk by a margin),
pixels that are bright (HSV value >= ``min_value``) and saturated (>= ``min_saturation``) vote
for red, yellow or green by hue; the lamp's position in the head (red on top, green at the
bottom) adds a vote, which keeps a washed-out lamp in rain or fog readable. The winner needs
``min_pixels`` votes (one in a head of under ``small_head_px`` pixels, far off, whose lamp is
one pixel) and a share of ``min_share`` of them, otherwise the state is unknown.
"""

from __future__ import annotations

import dataclasses

import cv2
import numpy as np

from asildrive.messages import TrafficLightState

# OpenCV hue is 0..179
_HUES = (
    (TrafficLightState.RED, ((0, 12), (165, 180))),
    (TrafficLightState.YELLOW, ((13, 38),)),
    (TrafficLightState.GREEN, ((39, 100),)),
)
_ROW = {TrafficLightState.RED: 0, TrafficLightState.YELLOW: 1, TrafficLightState.GREEN: 2}


@dataclasses.dataclass(frozen=True)
class LightColourConfig:
    min_value: int = 150
    min_saturation: int = 90
    min_pixels: int = 2
    small_head_px: float = 12.0  # a head of fewer pixels (over 40 m off at 320 px) has a lamp
    # of one pixel: one vote is all it can give
    min_share: float = 0.55
    position_weight: float = 0.5  # votes added per pixel in the lamp's expected third


@dataclasses.dataclass(frozen=True, slots=True)
class LightReading:
    state: TrafficLightState
    confidence: float
    votes: tuple[int, int, int]  # red, yellow, green pixels


def classify_light(
    image: np.ndarray,
    box: tuple[float, float, float, float],
    config: LightColourConfig | None = None,
) -> LightReading:
    """The colour shown inside ``box`` (u0, v0, u1, v1 in pixels) of an RGB image."""
    c = config or LightColourConfig()
    patch = _patch(image, box)
    if patch is None:
        return LightReading(TrafficLightState.UNKNOWN, 0.0, (0, 0, 0))
    hsv = cv2.cvtColor(patch, cv2.COLOR_RGB2HSV)
    h, s, v = hsv[:, :, 0], hsv[:, :, 1], hsv[:, :, 2]
    lit = (v >= c.min_value) & (s >= c.min_saturation)
    rows = np.arange(patch.shape[0])[:, None] * 3 // max(patch.shape[0], 1)
    scores, votes = [], []
    for state, bands in _HUES:
        in_band = np.zeros(h.shape, dtype=bool)
        for lo, hi in bands:
            in_band |= (h >= lo) & (h < hi)
        mask = lit & in_band
        n = int(mask.sum())
        votes.append(n)
        scores.append(n + c.position_weight * int((mask & (rows == _ROW[state])).sum()))
    total = sum(scores)
    best = int(np.argmax(scores))
    needed = 1 if patch.shape[0] * patch.shape[1] < c.small_head_px else c.min_pixels
    if votes[best] < needed or total <= 0 or scores[best] / total < c.min_share:
        return LightReading(TrafficLightState.UNKNOWN, 0.0, tuple(votes))  # type: ignore[arg-type]
    confidence = min(1.0, scores[best] / total * min(1.0, votes[best] / (4.0 * c.min_pixels)))
    return LightReading(_HUES[best][0], confidence, tuple(votes))  # type: ignore[arg-type]


def _patch(image: np.ndarray, box: tuple[float, float, float, float]) -> np.ndarray | None:
    h, w = image.shape[:2]
    u0, v0 = max(int(box[0]), 0), max(int(box[1]), 0)
    u1, v1 = min(int(np.ceil(box[2])), w), min(int(np.ceil(box[3])), h)
    if u1 - u0 < 1 or v1 - v0 < 2:
        return None
    return np.ascontiguousarray(image[v0:v1, u0:u1])
