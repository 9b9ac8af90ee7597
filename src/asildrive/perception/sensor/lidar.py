"""LiDAR processing: a point cloud -> ground, obstacle clusters and the free space ahead.

Steps (numbers in :class:`LidarProcessorConfig`):

1. Own-body returns (inside the ego's footprint) are dropped.
2. Ground removal: a plane ``z = a x + b y + c`` fitted by least squares to the low points near
   the car (refitted once on its inliers; ``z = 0`` when too few); points higher than
   ``obstacle_height_m`` above it and up to ``max_height_m`` are obstacles.
3. Structures: a grid cell (``cell_m``) holding a return above ``max_height_m`` (higher than any
   road user) is a building's wall, it and its 8 neighbours; obstacle points there are
   *structure*, the others *road users* (a car 1 m from a wall stays a road user). A wall
   closer than about 9 m rises above the field of view before 4 m: beside the front corridor,
   a return higher than ``structure_min_height_m`` (above cars, cyclists and pedestrians) that
   reaches the top of the field of view at its distance marks a wall too; inside the corridor
   only the strict rule holds (nothing ahead is waved away as a building).
4. Grid clustering, road users and structures apart: their cells on the grid, dilated by
   ``join_cells`` (points up to about ``(2 join_cells + 1) cell_m`` apart join), 8-connected
   components; a cluster's centroid, extent and size come from its points.
5. Free space: the nearest road-user point in the privileged model's sectors
   (:class:`asildrive.perception.privileged.PrivilegedConfig`): in the frame of the ego's front
   bumper, bent along the lane's arc ahead (``y - curvature / 2 * x**2``), *front* is
   ``|y| <= corridor_half_width_m`` (distance ``x``), *front-left* / *front-right* are
   ``corridor_half_width_m < +-y <= corridor_half_width_m + side_sector_width_m`` up to
   ``side_sector_range_m`` ahead (distance ``hypot(x, y)``); as an actor there, a cluster in
   front counts there only, and one reaching back beside the ego (behind the front bumper) in
   no side sector. An empty sector reads as the sensing range: the spec's range, or the
   farthest return when the weather cut it short. As in the privileged model, buildings do not
   count there; the nearest structure in the front corridor is reported apart
   (``front_structure_m``).

Only the cloud, the spec, the ego's size and the lane curvature (the camera's estimate in sensor
mode) come in: no ground truth.
"""

from __future__ import annotations

import dataclasses
import math

import cv2
import numpy as np

from asildrive.corridor import Corridor, Points
from asildrive.defaults import EGO_LENGTH_M, EGO_WIDTH_M
from asildrive.perception.privileged import PrivilegedConfig
from asildrive.world.sensors.spec import LidarSpec


@dataclasses.dataclass(frozen=True)
class LidarProcessorConfig:
    """Every number of the processing (the sector shapes are the privileged model's)."""

    ego_length_m: float = EGO_LENGTH_M  # the ego car, for the front bumper ...
    ego_width_m: float = EGO_WIDTH_M  # ... and the own-body filter
    self_margin_m: float = 0.2  # returns this close around the footprint are the ego's own
    ground_band_m: float = 0.4  # plane-fit candidates: |z| below this ...
    ground_fit_range_m: float = 30.0  # ... and this close (horizontally)
    ground_inlier_m: float = 0.1  # the refit keeps points this close to the first plane
    ground_min_points: int = 30  # fewer candidates: the plane z = 0
    obstacle_height_m: float = 0.2  # above the ground plane: an obstacle ...
    max_height_m: float = 4.0  # ... up to this (higher: overhangs, canopies; ignored)
    structure_min_height_m: float = 2.5  # a near wall beside the corridor is higher than this
    fov_top_margin_m: float = 0.3  # ... and reaches within this of the top of the view
    cell_m: float = 0.5  # clustering grid
    join_cells: int = 1  # dilation radius of the occupied cells
    full_range_fraction: float = 0.9  # a farthest return beyond this share of the spec's range
    # means the weather did not cut the range: empty sectors read as the spec's range
    sectors: PrivilegedConfig = dataclasses.field(default_factory=PrivilegedConfig)


@dataclasses.dataclass(frozen=True, slots=True)
class LidarCluster:
    """One obstacle cluster in the ego frame (m)."""

    centroid: tuple[float, float, float]
    extent: tuple[float, float, float]  # max - min of its points along x, y, z
    n_points: int
    structure: bool = False  # a building's
    top_m: float = 0.0  # its highest return, ego frame (the road near the car is at z = 0)


@dataclasses.dataclass(frozen=True, slots=True)
class LidarResult:
    """What one cloud says. Distances (m) from the ego's front bumper to the nearest road user
    in each sector; an empty sector reads ``range_m``."""

    front_distance_m: float
    front_left_distance_m: float
    front_right_distance_m: float
    front_structure_m: float  # the nearest building in the front corridor, ``range_m`` if none
    range_m: float  # the sensing range this cloud shows
    clusters: tuple[LidarCluster, ...]
    ground_points: int
    obstacle_points: int  # road users and structures up to max_height_m


class LidarProcessor:
    """Stateless: the same cloud and curvature give the same result."""

    def __init__(
        self, spec: LidarSpec | None = None, config: LidarProcessorConfig | None = None
    ) -> None:
        self.spec = spec or LidarSpec()
        self.config = config or LidarProcessorConfig()
        c = self.config
        self._half = math.ceil(self.spec.range_m / c.cell_m) + c.join_cells + 2
        size = 2 * c.join_cells + 1
        self._join = np.ones((size, size), dtype=np.uint8)
        self._near = np.ones((3, 3), dtype=np.uint8)

    def process(
        self, points: np.ndarray, curvature_1pm: float = 0.0, path: Points = ()
    ) -> LidarResult:
        """Ground, clusters and sector distances of one cloud, float (N, >= 3) in the ego frame;
        the sectors along the planned ``path`` (bumper frame; empty: the lane's arc)."""
        c = self.config
        xyz = self._own_body_removed(np.asarray(points, dtype=np.float64)[:, :3])
        reach = self._reach(xyz)
        height = xyz[:, 2] - self._ground_plane(xyz)
        ground = height <= c.obstacle_height_m
        tall = height > c.max_height_m
        obstacles = xyz[~ground & ~tall]
        cells = self._cells(obstacles)
        structure = self._structures(xyz, height, obstacles, cells, curvature_1pm, path)
        users = ~structure
        labels = self._split_labels(cells, users)
        front, left, right = self.sector_distances(
            obstacles[users], curvature_1pm, reach, labels[users], path
        )
        wall = self.sector_distances(obstacles[structure], curvature_1pm, reach, path=path)[0]
        return LidarResult(
            front_distance_m=front,
            front_left_distance_m=left,
            front_right_distance_m=right,
            front_structure_m=wall,
            range_m=reach,
            clusters=self._clusters(obstacles, labels, structure),
            ground_points=int(ground.sum()),
            obstacle_points=len(obstacles),
        )

    def sector_distances(
        self,
        obstacles: np.ndarray,
        curvature_1pm: float,
        reach: float,
        labels: np.ndarray | None = None,
        path: Points = (),
    ) -> tuple[float, float, float]:
        """Front, front-left, front-right distances (m) of obstacle points (M, >= 2) in the ego
        frame, capped at ``reach``. With cluster ``labels`` (M,), as for an actor in the
        privileged model, a cluster in front counts there only, and one reaching back beside
        the ego (behind the front bumper) in no side sector."""
        s = self.config.sectors
        x, y = self._bumper_frame(obstacles, curvature_1pm, path)
        ahead = x > 0.0
        front = self._front_corridor(x, y)
        side = ahead & (x <= s.side_sector_range_m)
        if labels is not None:
            held = (front | ~ahead) & (labels > 0)
            side &= ~np.isin(labels, labels[held])
        outer = s.corridor_half_width_m + s.side_sector_width_m
        left = side & (y > s.corridor_half_width_m) & (y <= outer)
        right = side & (-y > s.corridor_half_width_m) & (-y <= outer)
        dist = np.hypot(x, y)
        return (
            min(float(x[front].min()), reach) if front.any() else reach,
            min(float(dist[left].min()), reach) if left.any() else reach,
            min(float(dist[right].min()), reach) if right.any() else reach,
        )

    # --- steps -----------------------------------------------------------------------------

    def _bumper_frame(
        self, points: np.ndarray, curvature_1pm: float, path: Points = ()
    ) -> tuple[np.ndarray, np.ndarray]:
        """Station along the corridor (the planned path, else the lane's arc) from the front
        bumper and offset from it (``asildrive.corridor``): the sectors' frame."""
        x = points[:, 0] - self.config.ego_length_m / 2.0
        if not len(x):
            return x, points[:, 1]
        station, offset, _ = Corridor.of(path, curvature_1pm).project(x, points[:, 1])
        return station, offset

    def _front_corridor(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return (x > 0.0) & (np.abs(y) <= self.config.sectors.corridor_half_width_m)

    def _view_top(self, xyz: np.ndarray) -> np.ndarray:
        """Height of the upper edge of the field of view above each point's ground position."""
        s = self.spec
        d = np.hypot(xyz[:, 0] - s.x_m, xyz[:, 1] - s.y_m)
        return s.z_m + d * math.tan(math.radians(s.upper_fov_deg))

    def _own_body_removed(self, xyz: np.ndarray) -> np.ndarray:
        c = self.config
        inside = (np.abs(xyz[:, 0]) <= c.ego_length_m / 2 + c.self_margin_m) & (
            np.abs(xyz[:, 1]) <= c.ego_width_m / 2 + c.self_margin_m
        )
        return xyz[~inside]

    def _reach(self, xyz: np.ndarray) -> float:
        """The spec's range, or the farthest return when that falls short of it (weather)."""
        s = self.spec
        if not len(xyz):
            return 0.0  # no returns at all: nothing can be called free
        d = xyz - (s.x_m, s.y_m, s.z_m)
        farthest = math.sqrt(float(np.einsum("ij,ij->i", d, d).max()))
        return s.range_m if farthest >= self.config.full_range_fraction * s.range_m else farthest

    def _ground_plane(self, xyz: np.ndarray) -> np.ndarray:
        """Ground height under each point: a least-squares plane of the low, near points."""
        c = self.config
        low = (np.abs(xyz[:, 2]) < c.ground_band_m) & (
            np.einsum("ij,ij->i", xyz[:, :2], xyz[:, :2]) < c.ground_fit_range_m**2
        )
        cand = xyz[low]
        plane = _fit_plane(cand, c.ground_min_points)
        if plane is None:
            return np.zeros(len(xyz))
        inliers = cand[np.abs(cand[:, 2] - _plane_z(plane, cand)) < c.ground_inlier_m]
        refit = _fit_plane(inliers, c.ground_min_points)
        return _plane_z(plane if refit is None else refit, xyz)

    def _cells(self, xyz: np.ndarray) -> np.ndarray:
        """Flat grid cell of each point, -1 off the grid."""
        h = self._half
        ij = np.floor(xyz[:, :2] / self.config.cell_m).astype(np.intp) + h
        on = (ij >= 0).all(axis=1) & (ij < 2 * h).all(axis=1)
        return np.where(on, ij[:, 1] * (2 * h) + ij[:, 0], -1)

    def _grid(self, cells: np.ndarray) -> np.ndarray:
        grid = np.zeros(4 * self._half * self._half, dtype=np.uint8)
        grid[cells[cells >= 0]] = 1
        return grid.reshape(2 * self._half, 2 * self._half)

    def _structures(
        self,
        xyz: np.ndarray,
        height: np.ndarray,
        obstacles: np.ndarray,
        cells: np.ndarray,
        curvature_1pm: float,
        path: Points = (),
    ) -> np.ndarray:
        """Bool per obstacle point: a building's (step 3 of the module docstring)."""
        c = self.config
        tall = height > c.max_height_m
        structure = self._structure(self._cells(xyz[tall]), cells)
        near_wall = ~tall & (height > c.structure_min_height_m)
        top = self._view_top(xyz[near_wall]) - c.fov_top_margin_m
        near_wall[near_wall] = height[near_wall] > top
        if near_wall.any():
            beside = ~self._front_corridor(*self._bumper_frame(obstacles, curvature_1pm, path))
            structure |= beside & self._structure(self._cells(xyz[near_wall]), cells)
        return structure

    def _structure(self, tall_cells: np.ndarray, cells: np.ndarray) -> np.ndarray:
        """Bool per obstacle point: in or beside a cell of ``tall_cells``."""
        if not len(tall_cells) or not len(cells):
            return np.zeros(len(cells), dtype=bool)
        near = cv2.dilate(self._grid(tall_cells), self._near).ravel()
        return (cells >= 0) & (near[np.maximum(cells, 0)] > 0)

    def _split_labels(self, cells: np.ndarray, users: np.ndarray) -> np.ndarray:
        """Cluster labels with road users and structures clustered apart (a car beside a wall
        is a cluster of its own)."""
        labels = np.zeros(len(cells), dtype=np.int32)
        labels[users] = self._labels(cells[users])
        walls = self._labels(cells[~users])
        labels[~users] = np.where(walls > 0, walls + labels.max(initial=0), 0)
        return labels

    def _labels(self, cells: np.ndarray) -> np.ndarray:
        """Component label per point (0: off the grid)."""
        grid = self._grid(cells)
        if self.config.join_cells > 0:
            grid = cv2.dilate(grid, self._join)
        _, image = cv2.connectedComponents(grid, connectivity=8)
        return np.where(cells >= 0, image.ravel()[np.maximum(cells, 0)], 0)

    def _clusters(
        self, obstacles: np.ndarray, labels: np.ndarray, structure: np.ndarray
    ) -> tuple[LidarCluster, ...]:
        """Centroid, extent, size and kind of each labelled group of points."""
        keep = labels > 0
        if not keep.any():
            return ()
        order = np.argsort(labels[keep], kind="stable")
        pts, labels = obstacles[keep][order], labels[keep][order]
        starts = np.flatnonzero(np.r_[True, labels[1:] != labels[:-1]])
        counts = np.diff(np.r_[starts, len(labels)])
        centroid = np.add.reduceat(pts, starts, axis=0) / counts[:, None]
        high = np.maximum.reduceat(pts, starts, axis=0)
        extent = high - np.minimum.reduceat(pts, starts, axis=0)
        walls = structure[keep][order][starts]  # one kind per cluster
        return tuple(
            LidarCluster(tuple(m), tuple(e), n, w, t)  # type: ignore[arg-type]
            for m, e, n, w, t in zip(
                centroid.tolist(),
                extent.tolist(),
                counts.tolist(),
                walls.tolist(),
                high[:, 2].tolist(),
                strict=True,
            )
        )


def _fit_plane(pts: np.ndarray, min_points: int) -> np.ndarray | None:
    """(a, b, c) of the least-squares plane z = a x + b y + c (normal equations), None for too
    few points or a degenerate spread."""
    if len(pts) < min_points:
        return None
    a = np.column_stack((pts[:, 0], pts[:, 1], np.ones(len(pts))))
    try:
        return np.linalg.solve(a.T @ a, a.T @ pts[:, 2])
    except np.linalg.LinAlgError:
        return None


def _plane_z(plane: np.ndarray, pts: np.ndarray) -> np.ndarray:
    return plane[0] * pts[:, 0] + plane[1] * pts[:, 1] + plane[2]
