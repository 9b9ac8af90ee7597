"""Lane detection on the camera image (paper, Section 3.1): edges + 2nd-order fits.

Per image (only the image and the camera's mount are used):

1. *Bird's-eye view*: the image's white channel (the minimum of R, G, B: paint is bright in all
   three, coloured things are not) is warped onto the ego frame's ground plane through the
   camera's ground homography (``x`` 4.5-26 m ahead of the ego centre, ``y`` +-8 m, cells of
   0.1 m x 0.05 m).
2. *Edges*: a lateral gradient pair (dark-bright-dark), ``min(I - I(y - d), I - I(y + d))``,
   above a threshold from the image's own noise; its row-wise peaks, with a sub-cell position,
   are the marking points. A peak must be wider than a hair (thin rain streaks fall off within
   one cell); the step to a sidewalk or a wide car gives none; rows crossed by many bars (a
   zebra) are dropped.
3. *Hough seeds*: the points vote for lines ``y = a + b x + c x^2`` over a grid of heading
   ``b`` and curvature ``c``. Candidates, in order: the pair of lines (left ``a > 0``, right
   ``a < 0``) a lane width apart with the most votes for both; the strongest line nearest the
   ego on each side.
4. *Windows and fits*: per line, windows growing along ``x`` (9, 14, 20, 26 m) keep the points
   within a band around the line predicted by a 2nd-order least-squares fit of the points so
   far. Both lines are then fitted at once as concentric circular arcs (a conic: offset,
   heading and curvature of the lane centre, and the half width) by weighted Gauss-Newton, the
   weights falling with distance (the road near the ego counts most); a line shorter than
   ``min_curve_extent_m`` is fitted straight. One line alone gets its own arc.
5. *Lane at the ego* (x = 0, the ego centre, not the camera): centre offset, heading error,
   curvature and lane width of the centre arc. A fitted pair must bound the ego, be a
   plausible width apart and not lie across the ego's heading, else the next candidate.

Confidence, per line ``support * extent * residual * contrast-to-noise`` (each in [0, 1]:
points against ``support_full``, x extent against ``extent_full_m``,
``exp(-(weighted rms / rms_scale)^2)``, median response over the image noise against
``snr_full``); both lines: their mean, one line: half of its own; times a factor falling from
1 at ``heading_ok_rad`` to 0.2 at ``max_heading_rad`` (a lane seen far across the heading is
mostly the road beyond a bend that starts or ends in the blind zone, extrapolated).

Fallback (documented for the caller): one line found -> the centre is that line moved half the
last two-line width (3.5 m before any) towards the ego's side; no line -> the last estimate is
held, its confidence times ``hold_decay`` per frame (``found_left = found_right = False``,
``held = True``); with nothing held: zeros with confidence 0. Fusion replaces a camera lane
below its confidence threshold by the map's.

Limits: the camera sees the road from 4.5 m ahead; where a bend starts, ends or reverses (an S)
inside that blind zone, offset and heading at the ego are extrapolated from the road beyond
(the centre line ``center_y(x)`` ahead stays right); the confidence factor on the heading
catches most of these frames.
"""

from __future__ import annotations

import dataclasses
import math

import cv2
import numpy as np

from asildrive.messages import LaneGeometry
from asildrive.world.sensors.spec import CameraSpec

Poly = tuple[float, float, float]  # y = a + b x + c x^2, ego frame [m]
Arc = tuple[float, float, float]  # a circular arc: y at x = 0 [m], heading [rad], curvature [1/m]


@dataclasses.dataclass(frozen=True)
class LaneConfig:
    x_near_m: float = 4.5  # bird's-eye window, ahead of the ego centre
    x_far_m: float = 26.0
    y_half_m: float = 8.0
    dx_m: float = 0.1
    dy_m: float = 0.05
    gradient_offset_m: float = 0.3  # lateral offset of the dark-bright-dark test
    min_threshold: float = 6.0  # grey levels
    noise_factor: float = 4.0  # threshold = max(min_threshold, noise_factor * noise sigma)
    min_width_ratio: float = 0.3  # response one cell beside a peak, relative to it
    zebra_lines_per_m: float = 0.5  # rows crossing more markings than this per metre: dropped
    seed_headings: tuple[float, ...] = tuple(np.linspace(-0.25, 0.25, 11))
    seed_curvatures: tuple[float, ...] = tuple(np.linspace(-0.03, 0.03, 9))
    seed_bin_m: float = 0.1
    min_seed_votes: int = 8
    max_votes: int = 800  # marking points subsampled for the vote
    pair_cells: int = 8  # grid cells searched for the best pair
    window_ends_m: tuple[float, ...] = (9.0, 14.0, 20.0, 26.0)  # growing windows
    window_bands_m: tuple[float, ...] = (0.45, 0.35, 0.3, 0.3)  # their half widths
    inlier_m: float = 0.22
    min_pixels: int = 25
    support_full: int = 120  # marking points (one per 0.1 m row) of a fully supported line
    rms_scale_m: float = 0.12
    extent_full_m: float = 10.0  # x extent of a fully supported line
    weight_decay_m: float = 4.0  # fit weights exp(-(x - nearest x) / this)
    min_curve_extent_m: float = 7.0  # shorter lines are fitted straight (curvature 0)
    snr_full: float = 20.0  # marking contrast / pixel noise of a clearly visible line
    width_range_m: tuple[float, float] = (2.6, 4.6)
    nominal_width_m: float = 3.5
    max_heading_rad: float = 0.4  # a lane line more across the ego's heading is not its lane
    heading_ok_rad: float = 0.1  # beyond this the confidence falls (to 0.2 x at the max)
    hold_decay: float = 0.7


@dataclasses.dataclass(frozen=True)
class LaneEstimate:
    """The lane at the ego, measured from one image (or held: see the module docstring)."""

    center_offset_m: float  # > 0: the ego is left of the lane centre
    curvature_1pm: float  # > 0: left bend
    heading_error_rad: float  # ego heading - lane heading
    lane_width_m: float
    confidence: float
    found_left: bool
    found_right: bool
    left: Arc | None = None  # the fitted lines in the ego frame (see ``Arc``)
    right: Arc | None = None
    held: bool = False

    def center_y(self, x_m: float) -> float:
        """Lateral position [m] of the lane centre ``x_m`` ahead of the ego (ego frame)."""
        return (
            -self.center_offset_m - self.heading_error_rad * x_m + self.curvature_1pm * x_m**2 / 2
        )

    def to_geometry(self, curve_threshold_1pm: float = 0.01) -> LaneGeometry:
        return LaneGeometry(
            center_offset_m=self.center_offset_m,
            curvature_1pm=self.curvature_1pm,
            heading_error_rad=self.heading_error_rad,
            lane_width_m=self.lane_width_m,
            is_curve=abs(self.curvature_1pm) > curve_threshold_1pm,
            confidence=self.confidence,
        )

    def to_trace(self) -> dict:
        return {
            "offset_m": round(self.center_offset_m, 3),
            "curvature_1pm": round(self.curvature_1pm, 4),
            "heading_rad": round(self.heading_error_rad, 4),
            "width_m": round(self.lane_width_m, 2),
            "confidence": round(self.confidence, 3),
            "left": self.found_left,
            "right": self.found_right,
            "held": self.held,
        }


@dataclasses.dataclass(frozen=True)
class MarkingPoints:
    """Marking centres on the ground (ego frame, sorted by x) and their response."""

    x: np.ndarray
    y: np.ndarray
    strength: np.ndarray  # dark-bright-dark response (grey levels)
    noise: float  # pixel noise sigma of the bird's-eye view


_ROW3 = np.ones((1, 3), np.uint8)  # a row neighbourhood for peaks

NO_LANE = LaneEstimate(0.0, 0.0, 0.0, 3.5, 0.0, False, False)


class BirdsEye:
    """The ground plane of the ego frame as a grid: row ``i`` at ``x = x0 + i dx``, column ``j``
    at ``y = -y_half + j dy`` (so the image's left is the grid's right)."""

    def __init__(self, spec: CameraSpec, x0: float, x1: float, y_half: float, dx: float, dy: float):
        self.spec = spec
        self.x0, self.dx, self.dy, self.y_half = x0, dx, dy, y_half
        self.rows = round((x1 - x0) / dx) + 1
        self.cols = round(2 * y_half / dy) + 1
        e = spec.ego_to_camera()
        hg = spec.intrinsics() @ np.column_stack((e[:3, 0], e[:3, 1], e[:3, 3]))
        grid = np.array([[0.0, dx, x0], [dy, 0.0, -y_half], [0.0, 0.0, 1.0]])
        self.to_image = hg @ grid  # grid (j, i, 1) -> image pixel
        self.x = x0 + dx * np.arange(self.rows)
        self.y = -y_half + dy * np.arange(self.cols)
        self.valid = self._valid()

    def _valid(self) -> np.ndarray:
        j, i = np.meshgrid(np.arange(self.cols, dtype=float), np.arange(self.rows, dtype=float))
        p = np.stack((j, i, np.ones_like(j)), axis=-1) @ self.to_image.T
        u, v = p[..., 0] / p[..., 2], p[..., 1] / p[..., 2]
        w, h = self.spec.width, self.spec.height
        return (p[..., 2] > 0) & (u >= 1) & (u <= w - 2) & (v >= 1) & (v <= h - 2)

    def warp(self, gray: np.ndarray) -> np.ndarray:
        flags = cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP
        return cv2.warpPerspective(gray, self.to_image, (self.cols, self.rows), flags=flags)


def white_channel(image: np.ndarray) -> np.ndarray:
    """Per-pixel minimum of R, G and B (uint8): a 1 x 3 erosion of the interleaved rows,
    read at each pixel's middle channel."""
    h, w = image.shape[:2]
    rows = np.ascontiguousarray(image).reshape(h, 3 * w)
    return np.ascontiguousarray(cv2.erode(rows, _ROW3)[:, 1::3])


class LaneDetector:
    """Camera-only lane estimate (takes the image and the camera's mount, nothing else)."""

    def __init__(self, spec: CameraSpec | None = None, config: LaneConfig | None = None) -> None:
        self.spec = spec or CameraSpec()
        self.config = c = config or LaneConfig()
        self.bev = BirdsEye(self.spec, c.x_near_m, c.x_far_m, c.y_half_m, c.dx_m, c.dy_m)
        self._shift = max(round(c.gradient_offset_m / c.dy_m), 1)
        b, cc = np.meshgrid(np.array(c.seed_headings), np.array(c.seed_curvatures), indexing="ij")
        self._seeds = np.column_stack((b.ravel(), cc.ravel())).astype(np.float32)
        self._nbins = round(2 * c.y_half_m / c.seed_bin_m) + 1
        self._offsets = (np.arange(len(self._seeds)) * self._nbins)[:, None].astype(np.int32)
        self._centers = -c.y_half_m + c.seed_bin_m * (np.arange(self._nbins - 2) + 1)
        self._pair_tables()
        k = self._shift
        valid = self.bev.valid[:, 2 * k :] & self.bev.valid[:, : -2 * k]
        self._valid_mid = valid.astype(np.float32)
        self._last: LaneEstimate | None = None
        horizon = self.spec.height / 2.0 - self.spec.focal_px * math.tan(
            math.radians(self.spec.pitch_down_deg)
        )
        self._ground_rows = int(np.clip(horizon + 0.15 * self.spec.height, 0, self.spec.height - 2))

    def _pair_tables(self) -> None:
        """Index tables of the pair search: right bin k, left bin k + shift (a lane width)."""
        c, centers = self.config, self._centers
        lo, hi = c.width_range_m
        self._pair_shifts = np.arange(round(lo / c.seed_bin_m), round(hi / c.seed_bin_m) + 1, 2)
        n = len(centers)
        left = np.arange(n)[None, :] + self._pair_shifts[:, None]
        self._pair_left = np.minimum(left, n - 1)
        self._pair_ok = (left < n) & (centers[None, :] < -0.4) & (centers[self._pair_left] > 0.4)

    def reset(self) -> None:
        """Forget the held estimate (a new episode)."""
        self._last = None

    def detect(self, image: np.ndarray) -> LaneEstimate:
        """The lane at the ego from one RGB image (see the module docstring for the method)."""
        pts = self.marking_points(image)
        estimate = None
        for left, right in self._seeds_for(pts.x, pts.y):
            tracks = [self._track(pts, s) if s is not None else None for s in (left, right)]
            estimate = self._estimate(tracks[0], tracks[1], pts.noise)
            if estimate is not None:
                break
        if estimate is None:
            return self._hold()
        self._last = estimate
        return estimate

    def marking_points(self, image: np.ndarray) -> MarkingPoints:
        """The marking centres of the bird's-eye view (ego frame, sorted by x): per row, the
        sub-cell peaks of the gradient-pair response."""
        white = white_channel(image)
        bev = self.bev.warp(white).astype(np.float32)
        noise = _noise_sigma(white[self._ground_rows :])
        resp, peak = self._markings(bev, noise)
        found = cv2.findNonZero(peak.view(np.uint8))
        if found is None:
            empty = np.zeros(0)
            return MarkingPoints(empty, empty, empty, noise)
        found = found.reshape(-1, 2)
        j, i = found[:, 0], found[:, 1]  # row-major: sorted by row, i.e. by x
        r0, r1, r2 = resp[i, j - 1], resp[i, j], resp[i, j + 1]
        curv = r0 - 2.0 * r1 + r2
        frac = np.where(curv < -1e-6, 0.5 * (r0 - r2) / np.minimum(curv, -1e-6), 0.0)
        y = self.bev.y[j + self._shift] + np.clip(frac, -0.5, 0.5) * self.config.dy_m
        return MarkingPoints(self.bev.x[i], y, r1, noise)

    def _markings(self, bev: np.ndarray, noise: float) -> tuple[np.ndarray, np.ndarray]:
        """The dark-bright-dark response (columns ``k .. cols-k`` of the view) and its
        row-wise peaks: above the threshold, wider than a hair (thin rain streaks fall off
        within one cell), in rows not crossed by a zebra's many bars."""
        c, k = self.config, self._shift
        mid = bev[:, k:-k]
        resp = cv2.min(cv2.subtract(mid, bev[:, : -2 * k]), cv2.subtract(mid, bev[:, 2 * k :]))
        resp = cv2.multiply(resp, self._valid_mid)
        threshold = max(c.min_threshold, c.noise_factor * noise)
        peak = (resp > threshold) & (resp >= cv2.dilate(resp, _ROW3))
        peak &= cv2.erode(resp, _ROW3) >= c.min_width_ratio * resp
        peak[:, 0] = peak[:, -1] = False
        crowded = np.count_nonzero(peak, axis=1) > c.zebra_lines_per_m * 2 * c.y_half_m
        peak[crowded] = False
        return resp, peak

    # --- seeds and fits --------------------------------------------------------------------

    def _seeds_for(self, x: np.ndarray, y: np.ndarray) -> list[tuple[Poly | None, Poly | None]]:
        """Hough-style vote over (heading, curvature): histograms of ``a`` per grid cell.
        Candidates in order: the best pair of lines left and right of the ego a lane width
        apart, then the strongest line nearest the ego on each side."""
        c = self.config
        if len(x) < c.min_seed_votes:
            return []
        hist, centers = self._votes(x, y)
        singles = (
            self._single(hist, centers, centers > 0.4),
            self._single(hist, centers, centers < -0.4),
        )
        pair = self._best_pair(hist, centers)
        if pair is None:
            return [singles]
        h, kl, kr = pair
        b, cc = self._seeds[h]
        return [((centers[kl], b, cc), (centers[kr], b, cc)), singles]

    def _votes(self, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Histograms (grid cell, 0.3 m bins of ``a``) of ``a = y - b x - c x^2``."""
        c = self.config
        if len(x) > c.max_votes:
            keep = np.linspace(0, len(x) - 1, c.max_votes).astype(int)
            x, y = x[keep], y[keep]
        nbins = self._nbins
        a = self._seeds[:, :1] * x.astype(np.float32) + self._seeds[:, 1:] * (x * x).astype(
            np.float32
        )
        idx = (
            (y.astype(np.float32) - a + (c.y_half_m + 0.5 * c.seed_bin_m)) / c.seed_bin_m
        ).astype(np.int32)
        idx = np.clip(idx, 0, nbins - 1) + self._offsets
        hist = np.bincount(idx.ravel(), minlength=len(self._seeds) * nbins).reshape(-1, nbins)
        hist[:, 0] = hist[:, -1] = 0  # the clipped outliers
        hist = hist[:, :-2] + hist[:, 1:-1] + hist[:, 2:]  # 0.3 m wide, centred on bins 1..n-2
        return hist, self._centers

    def _best_pair(self, hist: np.ndarray, centers: np.ndarray) -> tuple[int, int, int] | None:
        """(grid cell, left bin, right bin) with the most votes for both lines, each line
        with at least ``min_seed_votes``, among the grid cells with the most voted bins."""
        c = self.config
        top = np.argsort(-hist.max(axis=1))[: c.pair_cells]
        left = hist[top][:, self._pair_left]  # (T, S, n)
        right = hist[top][:, None, :]
        both = self._pair_ok[None] & (np.minimum(left, right) >= c.min_seed_votes)
        score = np.where(both, left + right, 0)
        h, si, kr = np.unravel_index(int(np.argmax(score)), score.shape)
        if score[h, si, kr] <= 0:
            return None
        return int(top[h]), int(kr + self._pair_shifts[si]), int(kr)

    def _single(self, hist: np.ndarray, centers: np.ndarray, side: np.ndarray) -> Poly | None:
        c = self.config
        masked = np.where(side[None, :], hist, 0)
        h = int(np.argmax(masked.max(axis=1)))
        row = masked[h]
        if row.max() < c.min_seed_votes:
            return None
        strong = np.nonzero(row >= max(c.min_seed_votes, 0.5 * row.max()))[0]
        k = strong[np.argmin(np.abs(centers[strong]))]  # the line nearest the ego
        b, cc = self._seeds[h]
        return centers[k], b, cc

    def _track(self, pts: MarkingPoints, seed: Poly) -> _Track | None:
        """Windows growing along x (near first) in a band around the line, each stage
        refitting a 2nd-order polynomial that predicts the next; the final band's points."""
        c = self.config
        x, y = pts.x, pts.y
        poly = np.array(seed, dtype=float)
        for x_max, band in zip(c.window_ends_m, c.window_bands_m, strict=True):
            end = int(np.searchsorted(x, x_max))
            near = np.abs(y[:end] - _poly_y(poly, x[:end])) < band
            if near.sum() >= 8:
                poly = _poly_fit(x[:end][near], y[:end][near], poly)
        keep = np.nonzero(np.abs(y - _poly_y(poly, x)) < c.inlier_m)[0]
        if len(keep) < c.min_pixels:
            return None
        xs, ys = x[keep], y[keep]
        return _Track(poly, xs, ys, float(np.median(pts.strength[keep])), float(xs[-1] - xs[0]))

    def _rms(self, track: _Track, arc: Arc) -> float:
        """Residual RMS of a track about a fitted line, weighted as the fit."""
        r = track.y - _arc_eval(arc, track.x)[0]
        wt = np.exp(-(track.x - track.x[0]) / self.config.weight_decay_m)
        return float(np.sqrt((wt * r * r).sum() / wt.sum()))

    def _quality(self, track: _Track, rms_m: float, noise: float) -> float:
        """support * extent * residual * contrast-to-noise terms, each in [0, 1]."""
        c = self.config
        support = min(1.0, len(track.x) / c.support_full)
        extent = min(1.0, track.extent_m / c.extent_full_m)
        snr = min(1.0, track.strength / max(noise, 1.0) / c.snr_full)
        return support * extent * snr * math.exp(-((rms_m / c.rms_scale_m) ** 2))

    # --- the lane --------------------------------------------------------------------------

    def _estimate(
        self, left: _Track | None, right: _Track | None, noise: float
    ) -> LaneEstimate | None:
        c = self.config
        if left is not None and right is not None:
            lane = self._pair(left, right, noise)
            if lane is not None:
                return lane
            keep_left = len(left.x) * left.strength >= len(right.x) * right.strength
            left, right = (left, None) if keep_left else (None, right)
        one = left or right
        if one is None:
            return None
        start = _poly_arc(one.poly)
        short = one.extent_m < c.min_curve_extent_m
        if short:
            start = (start[0], start[1], 0.0)
        arc = _arc_fit(one.x, one.y, start, c.weight_decay_m, short)
        if not self._plausible(arc, 1.0 if one is left else -1.0):
            return None
        quality = self._quality(one, self._rms(one, arc), noise)
        width = self._last.lane_width_m if self._last and not self._last.held else c.nominal_width_m
        center = _parallel(arc, -width / 2.0 if one is left else width / 2.0)
        return self._lane(center, width, 0.5 * quality, left, right, arc)

    def _pair(self, left: _Track, right: _Track, noise: float) -> LaneEstimate | None:
        """Both lines fitted at once as concentric arcs, if a plausible lane width apart."""
        c = self.config
        la, ra = _poly_arc(left.poly), _poly_arc(right.poly)
        heading = (la[1] + ra[1]) / 2.0
        width = (la[0] - ra[0]) * math.cos(heading)
        lo, hi = c.width_range_m
        if not lo <= width <= hi:
            return None
        start = ((la[0] + ra[0]) / 2.0, heading, (la[2] + ra[2]) / 2.0)
        short = max(left.extent_m, right.extent_m) < c.min_curve_extent_m
        if short:
            start = (start[0], start[1], 0.0)
        center, half = _pair_fit(left, right, start, width / 2.0, c.weight_decay_m, short)
        if not (lo <= 2.0 * half <= hi and self._plausible(center, 0.0)):
            return None
        l_arc, r_arc = _parallel(center, half), _parallel(center, -half)
        if not (self._plausible(l_arc, 1.0) and self._plausible(r_arc, -1.0)):
            return None
        ql = self._quality(left, self._rms(left, l_arc), noise)
        qr = self._quality(right, self._rms(right, r_arc), noise)
        lane = self._lane(center, 2.0 * half, (ql + qr) / 2.0, left, right, l_arc)
        return dataclasses.replace(lane, right=r_arc)

    def _plausible(self, arc: Arc, side: float) -> bool:
        """A lane line the ego drives beside: on its side at the ego, within a lane width
        (``side`` > 0 left, < 0 right, 0 the lane centre) and not across the ego's heading."""
        a, phi, _ = arc
        near = a * side >= 0.3 * abs(side) and abs(a) <= self.config.width_range_m[1] - 0.3
        return abs(phi) <= self.config.max_heading_rad and near

    def _lane(
        self,
        center: Arc,
        width: float,
        conf: float,
        left: _Track | None,
        right: _Track | None,
        line: Arc,
    ) -> LaneEstimate:
        a, phi, kappa = center
        c = self.config
        # a lane seen far across the ego's heading is mostly the road beyond a bend that
        # starts or ends in the blind zone (the first metres): extrapolated, less certain
        turn = 1.0 - (abs(phi) - c.heading_ok_rad) / (c.max_heading_rad - c.heading_ok_rad)
        conf *= float(np.clip(turn, 0.2, 1.0))
        return LaneEstimate(
            center_offset_m=-a * math.cos(phi),
            curvature_1pm=kappa,
            heading_error_rad=-phi,
            lane_width_m=width,
            confidence=float(np.clip(conf, 0.0, 1.0)),
            found_left=left is not None,
            found_right=right is not None,
            left=line if left is not None else None,
            right=line if right is not None else None,
        )

    def _hold(self) -> LaneEstimate:
        if self._last is None:
            return NO_LANE
        self._last = dataclasses.replace(
            self._last,
            confidence=self._last.confidence * self.config.hold_decay,
            found_left=False,
            found_right=False,
            held=True,
        )
        return self._last


@dataclasses.dataclass(frozen=True)
class _Track:
    """One line's points (ego frame) found around its seed."""

    poly: np.ndarray  # the windows' last 2nd-order fit (a, b, c)
    x: np.ndarray
    y: np.ndarray
    strength: float  # median response of its points (grey levels)
    extent_m: float  # x extent of its points


def _poly_fit(x: np.ndarray, y: np.ndarray, prior: np.ndarray) -> np.ndarray:
    """Least squares ``y = a + b x + c x^2`` (x centred); over less than 4 m of x only a
    line is fitted and the prior's curvature kept."""
    x0 = float(x.mean())
    t = x - x0
    if t[-1] - t[0] < 4.0:
        r = y - prior[2] * x * x
        b = float((t * r).sum() / max(float((t * t).sum()), 1e-9))
        return np.array([float(r.mean()) - b * x0, b, prior[2]])
    t2 = t * t
    s1, s2, s3, s4 = t.sum(), t2.sum(), (t2 * t).sum(), (t2 * t2).sum()
    m = np.array([[len(t), s1, s2], [s1, s2, s3], [s2, s3, s4]])
    try:
        a, b, c = np.linalg.solve(m, np.array([y.sum(), (y * t).sum(), (y * t2).sum()]))
    except np.linalg.LinAlgError:
        return prior
    return np.array([a - b * x0 + c * x0 * x0, b - 2.0 * c * x0, c])


def _poly_y(poly: np.ndarray, x: np.ndarray) -> np.ndarray:
    return poly[0] + poly[1] * x + poly[2] * x * x


def _poly_arc(poly: np.ndarray) -> Arc:
    """The arc with the polynomial's offset, heading and curvature at x = 0."""
    a, b, c = poly
    return float(a), math.atan(b), float(2.0 * c / (1.0 + b * b) ** 1.5)


def _arc_eval(arc: Arc, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """y(x) of the circular arc through (0, a) with heading ``phi`` and curvature ``kappa``
    (> 0 left), and dy/dphi, dy/dkappa. The form
    ``y = a + x (kappa x + 2 sin phi) / (cos phi + sqrt(1 - (kappa x + sin phi)^2))`` stays
    exact and finite as ``kappa`` -> 0 (a straight line)."""
    a, phi, kappa = arc
    s, c = math.sin(phi), math.cos(phi)
    u = kappa * x + s
    root = np.sqrt(np.maximum(1.0 - u * u, 1e-4))
    num, den = x * (kappa * x + 2.0 * s), c + root
    y = a + num / den
    d_den_phi = -s - u * c / root
    d_phi = (2.0 * x * c * den - num * d_den_phi) / (den * den)
    d_kappa = (x * x * den + num * u * x / root) / (den * den)
    return y, d_phi, d_kappa


def _solve_step(jac: np.ndarray, resid: np.ndarray, wt: np.ndarray, damp: np.ndarray):
    jw = jac * wt[:, None]
    try:
        return np.linalg.solve(jw.T @ jac + np.diag(damp) * wt.sum(), jw.T @ resid)
    except np.linalg.LinAlgError:
        return None


def _arc_fit(
    x: np.ndarray,
    y: np.ndarray,
    start: Arc,
    decay_m: float,
    fix_curvature: bool,
    iterations: int = 4,
) -> Arc:
    """Weighted Gauss-Newton least squares of an arc from ``start``; weights fall with
    distance (``exp(-(x - x_min) / decay_m)``): the road near the ego counts most. A short
    stretch of line cannot tell its curvature: ``fix_curvature`` keeps the start's."""
    p = np.array(start, dtype=float)
    wt = np.exp(-(x - x[0]) / decay_m)
    jac = np.ones((len(x), 3))
    damp = _FIXED[:3] if fix_curvature else _DAMP[:3]
    for _ in range(iterations):
        base, jac[:, 1], jac[:, 2] = _arc_eval((p[0], p[1], p[2]), x)
        delta = _solve_step(jac, y - base, wt, damp)
        if delta is None:
            break
        p = _clip_arc(p + delta)
        if abs(delta[2]) < 1e-6 and abs(delta[0]) < 1e-4:
            break
    return float(p[0]), float(p[1]), float(p[2])


_DAMP = np.array([1e-8, 1e-6, 1e-4, 1e-8])  # a little damping, most on the curvature
_FIXED = np.array([1e-8, 1e-6, 1e9, 1e-8])  # the curvature held


def _clip_arc(p: np.ndarray) -> np.ndarray:
    p[1] = min(max(p[1], -1.2), 1.2)
    p[2] = min(max(p[2], -0.2), 0.2)
    return p


def _parallel(center: Arc, d: float) -> Arc:
    """The arc ``d`` to the left of ``center`` (same centre of curvature)."""
    a, phi, kappa = center
    return a + d / math.cos(phi), phi, kappa / max(1.0 - kappa * d, 0.2)


def _pair_fit(
    left: _Track,
    right: _Track,
    start: Arc,
    half: float,
    decay_m: float,
    fix_curvature: bool,
    iterations: int = 4,
) -> tuple[Arc, float]:
    """Both lines as concentric arcs ``half`` left and right of a centre arc: weighted
    Gauss-Newton over (centre offset, heading, curvature, half width) from ``start``."""
    x = np.concatenate((left.x, right.x))
    y = np.concatenate((left.y, right.y))
    wt = np.exp(-(x - min(left.x[0], right.x[0])) / decay_m)
    n = len(left.x)
    p = np.array([*start, half], dtype=float)
    jac = np.empty((len(x), 4))
    base = np.empty(len(x))
    for _ in range(iterations):
        a, phi, kappa, h = p
        cos_phi = math.cos(phi)
        for sl, side, pts in ((slice(0, n), 1.0, left.x), (slice(n, None), -1.0, right.x)):
            d = side * h
            k_den = max(1.0 - kappa * d, 0.2)
            arc = (a + d / cos_phi, phi, kappa / k_den)
            yy, dphi, dkap = _arc_eval(arc, pts)
            base[sl] = yy
            jac[sl, 0] = 1.0
            jac[sl, 1] = dphi + d * math.sin(phi) / cos_phi**2
            jac[sl, 2] = dkap / k_den**2
            jac[sl, 3] = side / cos_phi + dkap * side * kappa**2 / k_den**2
        delta = _solve_step(jac, y - base, wt, _FIXED if fix_curvature else _DAMP)
        if delta is None:
            break
        p = _clip_arc(p + delta)
        if np.abs(delta).max() < 1e-5:
            break
    return (float(p[0]), float(p[1]), float(p[2])), float(p[3])


def _noise_sigma(gray: np.ndarray) -> float:
    """Robust pixel-noise sigma of an image region (MAD of horizontal differences)."""
    d = np.abs(np.diff(gray[::3].astype(np.int16), axis=1))
    return float(np.median(d)) * 1.4826 / math.sqrt(2.0) if d.size else 0.0
