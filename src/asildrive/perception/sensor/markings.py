"""Horizontal road markings from the camera image (paper, Section 3.1, intersection detector):
stop lines, zebra crossings and the lane width.

A camera without roll or yaw on the ego sees each image row as one line ``x = const`` of the
ground, so the detector works on image rows 4.5 to 32 m ahead: each row is sampled laterally
every 0.1 m across the ego lane and the lane on its left, along the lane estimate's centre line
when one is given (and only as far as that line bends less than ``max_bend_m`` from its
tangent), else straight ahead and only up to ``unknown_lane_range_m``.

- *Stop line*: a bright bar across the whole lane raises the row's floor (the 10th percentile
  of the lane's interior, which lane lines, rain streaks and a zebra's bars do not move) above
  the asphalt reference (the mean floor 0.6-2.1 m beyond the row on either side: a thin bar
  does not move it and smooth gradients, e.g. the headlight cone, cancel). Far away a 0.5 m
  bar covers only a fraction of a row's ground depth (known from the camera model), so the
  raise needed is ``bar_fraction`` of the lane lines' contrast times that fraction (and at
  least ``noise_factor`` noise sigmas). A bar row is uniform across the lane (a kerb or
  sidewalk entering it is not); the raised rows span at most ``bar_max_m`` of ground (a car or
  the kerb beyond a junction span more) and are followed by asphalt. Inside a zebra band the
  raise counts over the band's own lowest floor (a stop line just before a zebra shares its
  first row). Distance: the mean ground x of the rows weighted by their share of the bar.
- *Crosswalk*: zebra bars (0.5 m every 1.0 m across the road) make a row's profile periodic:
  normalised autocorrelation at a 1.0 m lag minus that at 0.5 m, with enough contrast; hazier
  rows joined to such a band count with it (hysteresis). Distance: the middle of the band
  (rows weighted by score and ground depth); its near and far edge are reported too.
- *Lane width*: the lane estimate's when given, else the distance between the two strongest
  line peaks left and right of the ego in the near rows (the nominal 3.5 m when unclear).

Distances are measured along the ego's x axis from the ego origin (its centre on the ground),
as everything in the ego frame; a stop line's distance is that of the bar's middle. The
world's ``IntersectionInfo.distance_m`` counts from the front bumper to the lane's end (the
bar's far edge): :meth:`MarkingEstimate.stop_distance_m` converts.
"""

from __future__ import annotations

import dataclasses
import math

import cv2
import numpy as np

from asildrive.perception.sensor.lanes import LaneEstimate, white_channel
from asildrive.world.sensors.spec import CameraSpec

STOP_BAR_M = 0.5  # depth of a stop line (as the world paints it)


@dataclasses.dataclass(frozen=True)
class MarkingConfig:
    x_near_m: float = 4.5  # rows analysed: ground x from the ego origin
    x_far_m: float = 32.0
    dy_m: float = 0.1  # lateral sampling
    side_m: float = 7.0  # sampled from the lane centre: -side/2 .. +side (the lane on the left)
    line_margin_m: float = 0.35  # the lane's interior keeps this far from its lines
    nominal_width_m: float = 3.5
    min_lane_confidence: float = 0.1  # a weaker lane estimate is not followed
    floor_percentile: float = 10.0
    ref_gap_m: float = 0.6  # asphalt reference: the floor of the rows this far (plus half a
    ref_width_m: float = 1.5  # row) to this much farther on either side
    noise_factor: float = 5.0  # a raise must exceed this many floor-noise sigmas
    bar_fraction: float = 0.2  # ... and this share of (marking contrast * bar coverage)
    bar_max_m: float = 1.5  # ground depth a stop line's raised rows may span
    bar_uniformity: float = 0.35  # a bar row's spread across the lane / its raise, at most
    max_bend_m: float = 2.0  # rows where the lane's centre bends farther sideways are not used
    unknown_lane_range_m: float = 12.0  # rows analysed without a lane estimate
    zebra_score: float = 0.35
    zebra_contrast: float = 4.0  # profile std over pixel noise
    zebra_score_low: float = 0.25  # rows joined to a zebra band need only these
    zebra_contrast_low: float = 2.0
    zebra_min_m: float = 1.5  # ground depth of a crosswalk band (or two rows far away)


@dataclasses.dataclass(frozen=True)
class MarkingEstimate:
    """Horizontal markings ahead; distances from the ego origin along its x axis [m]."""

    stop_line: bool
    stop_line_m: float
    stop_line_confidence: float
    crosswalk: bool
    crosswalk_m: float  # middle of the zebra band
    crosswalk_near_m: float
    crosswalk_far_m: float
    crosswalk_confidence: float
    lane_width_m: float

    def stop_distance_m(self, front_m: float) -> float:
        """Distance from a point ``front_m`` ahead of the ego origin (its front bumper: half
        its length) to where the stop line asks it to stop (the bar's far edge, the lane's
        end): the convention of ``IntersectionInfo.distance_m``."""
        return self.stop_line_m + STOP_BAR_M / 2.0 - front_m

    def to_trace(self) -> dict:
        return {
            "stop_line": self.stop_line,
            "stop_line_m": round(self.stop_line_m, 2),
            "stop_conf": round(self.stop_line_confidence, 3),
            "crosswalk": self.crosswalk,
            "crosswalk_m": round(self.crosswalk_m, 2),
            "crosswalk_conf": round(self.crosswalk_confidence, 3),
            "lane_width_m": round(self.lane_width_m, 2),
        }


class MarkingDetector:
    """Stop lines, crosswalks and the lane width from one image (and the camera's mount)."""

    def __init__(self, spec: CameraSpec | None = None, config: MarkingConfig | None = None):
        self.spec = spec or CameraSpec()
        self.config = config or MarkingConfig()
        self._rows_geometry()

    def _rows_geometry(self) -> None:
        """Image rows of the analysed ground, their ground x and footprint, and the lateral
        sampling offsets."""
        spec, c = self.spec, self.config
        e = spec.ego_to_camera()
        hg = spec.intrinsics() @ np.column_stack((e[:3, 0], e[:3, 1], e[:3, 3]))
        self._hg, hg_inv = hg, np.linalg.inv(hg)
        v = np.arange(spec.height, dtype=float)
        x = _ground_x(hg_inv, spec.width / 2.0, v)
        rows = np.nonzero((x >= c.x_near_m) & (x <= c.x_far_m))[0]
        self._v = rows.astype(np.float32)
        self._x = x[rows]
        near, far = (
            _ground_x(hg_inv, spec.width / 2.0, rows + 0.5),
            _ground_x(hg_inv, spec.width / 2.0, rows - 0.5),
        )
        self._near_x, self._far_x = near, far
        self._coverage = np.minimum(1.0, STOP_BAR_M / np.maximum(far - near, 1e-3))
        self._y = np.arange(-c.side_m / 2.0, c.side_m + 1e-9, c.dy_m)
        self._ring = self._ring_rows()
        self._ground_rows = int(rows[0]) if len(rows) else spec.height - 1

    def _ring_rows(self) -> tuple[tuple[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]:
        """Row index ranges [lo, hi) of each row's reference ring, farther and nearer (rows
        run far to near, so x falls with the index)."""
        c = self.config
        x, depth = self._x, self._far_x - self._near_x
        inner = c.ref_gap_m + depth / 2.0
        outer = inner + c.ref_width_m
        # farther rows: x in [x + inner, x + outer]; x is decreasing, so use the reversed order
        rev = -x
        far_lo = np.searchsorted(rev, -(x + outer), side="left")
        far_hi = np.searchsorted(rev, -(x + inner), side="right")
        near_lo = np.searchsorted(rev, -(x - inner), side="left")
        near_hi = np.searchsorted(rev, -(x - outer), side="right")
        idx = np.arange(len(x))
        far_hi = np.minimum(far_hi, idx)  # at least one row away
        near_lo = np.maximum(near_lo, idx + 1)
        far_lo = np.minimum(far_lo, np.maximum(far_hi - 1, 0))  # at least one row wide
        near_hi = np.maximum(near_hi, np.minimum(near_lo + 1, len(x)))
        return (far_lo, far_hi), (near_lo, near_hi)

    def detect(self, image: np.ndarray, lane: LaneEstimate | None = None) -> MarkingEstimate:
        """Markings in an RGB image; ``lane`` (the lane detector's estimate of the same image)
        centres the lane's samples, else the lane is taken straight ahead of the ego."""
        c = self.config
        white = white_channel(image)
        noise = _noise(white[self._ground_rows :])
        use_lane = lane is not None and lane.confidence >= c.min_lane_confidence
        width = lane.lane_width_m if use_lane else c.nominal_width_m
        strip = self._strip(white, lane if use_lane else None)
        in_range = self._x <= self._reach(lane if use_lane else None)
        road = strip[:, self._columns(-width / 2 + 0.1, 1.5 * width - 0.1)]
        score, spread = _periodicity(road, round(1.0 / c.dy_m), round(0.5 / c.dy_m))
        core = (score > c.zebra_score) & (spread > c.zebra_contrast * noise) & in_range
        loose = (score > c.zebra_score_low) & (spread > c.zebra_contrast_low * noise) & in_range
        zebra_rows = _hysteresis(core, loose)  # a band's hazier far rows count with it
        stop = self._stop_line(strip, width, noise, zebra_rows, in_range)
        zebra = self._crosswalk(zebra_rows, score)
        measured = width if use_lane else self._lane_width(strip, noise)
        return MarkingEstimate(*stop, *zebra, measured)

    def _reach(self, lane: LaneEstimate | None) -> float:
        """Ground x up to which the rows follow the lane: while its centre stays within
        ``max_bend_m`` of its tangent; without a lane the road is taken straight, not far."""
        c = self.config
        if lane is None:
            return c.unknown_lane_range_m
        return math.sqrt(2.0 * c.max_bend_m / max(abs(lane.curvature_1pm), 1e-6))

    def _strip(self, white: np.ndarray, lane: LaneEstimate | None) -> np.ndarray:
        """(rows, samples) float32: each analysed row sampled at ``centre(x) + y``."""
        x = self._x
        center = np.array([lane.center_y(float(v)) for v in x]) if lane is not None else 0.0 * x
        gy = center[:, None] + self._y[None, :]
        gx = np.broadcast_to(x[:, None], gy.shape)
        p = self._hg @ np.stack((gx.ravel(), gy.ravel(), np.ones(gy.size)))
        u = (p[0] / p[2]).reshape(gy.shape).astype(np.float32)
        v = np.broadcast_to(self._v[:, None], gy.shape).astype(np.float32)
        return cv2.remap(white, u, v, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE).astype(
            np.float32
        )

    def _columns(self, lo: float, hi: float) -> slice:
        return slice(int(np.searchsorted(self._y, lo)), int(np.searchsorted(self._y, hi)))

    # --- stop line -------------------------------------------------------------------------

    def _stop_line(
        self,
        strip: np.ndarray,
        width: float,
        noise: float,
        zebra_rows: np.ndarray,
        in_range: np.ndarray,
    ) -> tuple[bool, float, float]:
        c = self.config
        inner = strip[:, self._columns(-width / 2 + c.line_margin_m, width / 2 - c.line_margin_m)]
        if inner.shape[1] < 4 or len(inner) < 8:
            return False, 0.0, 0.0
        raise_, need = self._bar_raise(strip, inner, width, noise, zebra_rows)
        hit = (raise_ > need) & in_range
        best = _best_run(hit, raise_ / np.maximum(need, 1e-6))
        if best is None or not self._bar_shaped(best, raise_, need):
            return False, 0.0, 0.0
        lo, hi = best
        # overlap of the bar with each row ~ raise * the row's ground depth; the neighbours
        # hold the rest of a bar that straddles two rows
        a, b = lo - 1, min(hi + 1, len(raise_))
        overlap = np.maximum(raise_[a:b], 0.0) * (self._far_x[a:b] - self._near_x[a:b])
        distance = float((overlap * self._x[a:b]).sum() / max(overlap.sum(), 1e-9))
        strength = float((raise_[lo:hi] / need[lo:hi]).max())
        return True, distance, float(min(1.0, (strength - 1.0) / 2.0 + 0.5))

    def _bar_raise(
        self,
        strip: np.ndarray,
        inner: np.ndarray,
        width: float,
        noise: float,
        zebra_rows: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Per row: the floor's raise over the asphalt nearby and the raise a bar needs
        (0 where the row is not uniform across the lane, as a bar is)."""
        c = self.config
        floor = np.percentile(inner, c.floor_percentile, axis=1)
        ref = self._ring_reference(floor)
        raise_ = floor - ref
        sigma = 1.25 * noise / math.sqrt(inner.shape[1] / 2.0)  # neighbours are correlated
        contrast = self._contrast(strip, width, ref)
        need = np.maximum(c.noise_factor * sigma, c.bar_fraction * contrast * self._coverage)
        # a zebra's blurred gaps raise its rows' floor too: there, count the raise over the
        # band's lowest floor (a stop line just before the zebra shares its nearest row)
        raise_ = np.where(zebra_rows, floor - _band_floor(floor, zebra_rows), raise_)
        # a bar is uniform across the lane (a kerb or sidewalk entering the lane is not)
        uniform = zebra_rows | (inner.std(axis=1) < c.bar_uniformity * np.maximum(raise_, 1e-6))
        return np.where(uniform, raise_, 0.0), need

    def _ring_reference(self, floor: np.ndarray) -> np.ndarray:
        """Per row, the mean floor of the rows ``ref_gap_m`` to ``ref_gap_m + ref_width_m``
        beyond it on either side (averaged; one side at the ends): a thin bar around the
        row does not move it, and a smooth gradient (headlights, haze) cancels."""
        cum = np.concatenate(([0.0], np.cumsum(floor)))
        means = []
        for lo, hi in self._ring:
            n = np.maximum(hi - lo, 0)
            means.append(np.where(n > 0, (cum[hi] - cum[lo]) / np.maximum(n, 1), np.nan))
        far, near = means
        both = np.where(np.isnan(far), near, np.where(np.isnan(near), far, (far + near) / 2.0))
        return np.where(np.isnan(both), floor, both)

    def _bar_shaped(self, run: tuple[int, int], raise_: np.ndarray, need: np.ndarray) -> bool:
        """A run of raised rows (far ``lo`` to near ``hi - 1``) that is thin and ends."""
        lo, hi = run
        if self._x[lo] - self._x[hi - 1] > self.config.bar_max_m + (
            self._far_x[lo] - self._near_x[lo]
        ):
            return False  # too deep for a bar: a car, the kerb beyond a junction
        return lo > 0 and raise_[lo - 1] <= need[lo - 1]  # else a step (kerb), not a bar

    def _contrast(self, strip: np.ndarray, width: float, ref: np.ndarray) -> np.ndarray:
        """Marking contrast (white paint over asphalt) from the right lane line's brightest
        samples in the nearest rows (0 where there is none, e.g. inside a junction)."""
        right = strip[:, self._columns(-width / 2 - 0.3, -width / 2 + 0.3)]
        peak = right.max(axis=1) - ref if right.shape[1] else np.zeros(len(ref))
        near = peak[-max(len(peak) // 3, 1) :]  # the nearest rows: lines several px wide
        return np.full(len(ref), max(float(np.median(near)), 0.0) if len(near) else 0.0)

    # --- crosswalk -------------------------------------------------------------------------

    def _crosswalk(
        self, zebra_rows: np.ndarray, score: np.ndarray
    ) -> tuple[bool, float, float, float, float]:
        c = self.config
        best = _best_run(zebra_rows, score)
        if best is None:
            return False, 0.0, 0.0, 0.0, 0.0
        lo, hi = best  # rows run far (lo) to near (hi - 1)
        near, far = float(self._near_x[hi - 1]), float(self._far_x[lo])
        if far - near < c.zebra_min_m and hi - lo < 2:
            return False, 0.0, 0.0, 0.0, 0.0
        conf = float(min(1.0, score[lo:hi].mean() * min(1.0, (far - near) / 3.0) * 1.5))
        depth = (self._far_x[lo:hi] - self._near_x[lo:hi]) * score[lo:hi]  # partial rows count less
        middle = float((depth * self._x[lo:hi]).sum() / max(depth.sum(), 1e-9))
        return True, middle, near, far, conf

    def _lane_width(self, strip: np.ndarray, noise: float) -> float:
        """Distance between the strongest line peaks left and right of the ego in the near
        rows (the nominal width where either is not clearly above the asphalt)."""
        c = self.config
        profile = np.median(strip[-max(len(strip) // 3, 1) :], axis=0)
        peaks = []
        for lo, hi in ((0.5, 3.0), (-3.0, -0.5)):
            part = profile[self._columns(lo, hi)]
            if not len(part) or part.max() - np.median(part) < c.noise_factor * noise:
                return c.nominal_width_m
            peaks.append(self._y[self._columns(lo, hi)][int(np.argmax(part))])
        return float(peaks[0] - peaks[1])


def _ground_x(hg_inv: np.ndarray, u: float, v: np.ndarray) -> np.ndarray:
    """Ground x (ego frame) of image rows ``v`` at column ``u`` (inf at and above the horizon)."""
    p = hg_inv @ np.stack((np.full(np.shape(v), u), np.asarray(v, float), np.ones(np.shape(v))))
    with np.errstate(divide="ignore", invalid="ignore"):
        x = p[0] / p[2]
    return np.where(p[2] > 0, x, np.inf)


def _noise(gray: np.ndarray) -> float:
    d = np.abs(np.diff(gray[::3].astype(np.int16), axis=1))
    return max(float(np.median(d)) * 1.4826 / math.sqrt(2.0), 0.7) if d.size else 1.0


def _best_run(hit: np.ndarray, weight: np.ndarray) -> tuple[int, int] | None:
    """The run of consecutive True rows with the largest weight sum, nearest first on ties
    (rows run far to near); (start, end) indices."""
    best, best_w, start = None, 0.0, None
    for i, h in enumerate(np.append(hit, False)):
        if h and start is None:
            start = i
        elif not h and start is not None:
            w = float(weight[start:i].sum())
            if w >= best_w:
                best, best_w = (start, i), w
            start = None
    return best


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(start, stop) of each run of True rows."""
    runs, start = [], None
    for i, b in enumerate(np.append(mask, False)):
        if b and start is None:
            start = i
        elif not b and start is not None:
            runs.append((start, i))
            start = None
    return runs


def _hysteresis(core: np.ndarray, loose: np.ndarray) -> np.ndarray:
    """The runs of ``loose`` rows that hold at least one ``core`` row."""
    out = np.zeros(len(core), dtype=bool)
    for start, stop in _runs(loose | core):
        out[start:stop] = core[start:stop].any()
    return out


def _band_floor(floor: np.ndarray, band: np.ndarray) -> np.ndarray:
    """Per row of each run of ``band`` rows, the run's lowest floor (elsewhere the floor)."""
    out = floor.copy()
    for start, stop in _runs(band):
        out[start:stop] = floor[start:stop].min()
    return out


def _periodicity(rows: np.ndarray, period: int, half: int) -> tuple[np.ndarray, np.ndarray]:
    """Per row: (autocorrelation at ``period`` - at ``half``) / 2 of the mean-free profile,
    and the profile's standard deviation."""
    d = rows - rows.mean(axis=1, keepdims=True)
    var = (d * d).mean(axis=1)
    if rows.shape[1] <= period:
        return np.zeros(len(rows)), np.sqrt(var)
    ac_p = (d[:, :-period] * d[:, period:]).mean(axis=1)
    ac_h = (d[:, :-half] * d[:, half:]).mean(axis=1)
    score = (ac_p - ac_h) / np.maximum(2.0 * var, 1e-6)
    return score, np.sqrt(var)
