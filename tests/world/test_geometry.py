"""Plane geometry of the world: paths, projections, boxes, polygons and line of sight."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asildrive.world.geometry import (
    Obstacles,
    Path,
    box_corners,
    convex_overlap,
    point_in_polygon,
    segment_hits_polygon,
)

R = 25.0  # [m] radius of the test arcs


def _arc(counter_clockwise: bool = True) -> Path:
    """A quarter circle of radius R around the origin, from (R, 0) to (0, R) when CCW."""
    angles = np.linspace(0.0, math.pi / 2.0, 61)  # a point every 1.5 deg (~0.65 m)
    pts = [(R * math.cos(a), R * math.sin(a)) for a in angles]
    return Path.from_points(pts if counter_clockwise else pts[::-1])


# --- Path.from_points ---------------------------------------------------------------------


def test_straight_line_east_is_resampled_at_one_metre() -> None:
    path = Path.from_points([(0.0, 0.0), (20.0, 0.0), (50.0, 0.0)])
    assert path.length == pytest.approx(50.0)
    assert len(path.s) == 51
    np.testing.assert_allclose(np.diff(path.s), 1.0)
    np.testing.assert_allclose(path.xy[:, 1], 0.0)
    np.testing.assert_allclose(path.xy[:, 0], np.arange(51.0))
    np.testing.assert_allclose(path.heading, 0.0, atol=1e-12)
    np.testing.assert_allclose(path.curvature, 0.0, atol=1e-12)


def test_straight_diagonal_line_heading_and_spacing() -> None:
    path = Path.from_points([(0.0, 0.0), (30.0, 40.0)], spacing_m=2.0)  # a 3-4-5 triangle
    assert path.length == pytest.approx(50.0)
    assert len(path.s) == 26
    np.testing.assert_allclose(path.heading, math.atan2(4.0, 3.0), atol=1e-12)
    np.testing.assert_allclose(path.curvature, 0.0, atol=1e-12)


def test_heading_north_is_pi_over_two() -> None:
    path = Path.from_points([(5.0, 0.0), (5.0, 10.0)])
    np.testing.assert_allclose(path.heading, math.pi / 2.0, atol=1e-12)


def test_counter_clockwise_arc_has_positive_curvature_one_over_r() -> None:
    path = _arc(counter_clockwise=True)
    assert path.length == pytest.approx(R * math.pi / 2.0, rel=1e-3)
    inner = path.curvature[5:-5]  # away from the ends (one-sided differences, smoothing)
    assert inner == pytest.approx(np.full(len(inner), 1.0 / R), rel=0.05)
    assert path.heading[0] == pytest.approx(math.pi / 2.0, abs=0.03)  # leaves (R, 0) north
    assert path.heading[-1] == pytest.approx(math.pi, abs=0.03)  # arrives at (0, R) west
    assert np.all(np.diff(path.heading) > 0.0)  # turning left all the way


def test_clockwise_arc_has_negative_curvature() -> None:
    path = _arc(counter_clockwise=False)
    inner = path.curvature[5:-5]
    assert inner == pytest.approx(np.full(len(inner), -1.0 / R), rel=0.05)
    assert np.all(np.diff(path.heading) < 0.0)


def test_heading_is_unwrapped_across_pi() -> None:
    # a CCW arc crossing the west direction (heading pi) must not jump by 2 pi
    angles = np.linspace(math.pi / 4.0, 3.0 * math.pi / 4.0, 41)
    path = Path.from_points([(R * math.cos(a), R * math.sin(a)) for a in angles])
    assert np.max(np.abs(np.diff(path.heading))) < 0.1
    assert path.heading[-1] > math.pi


def test_duplicate_points_are_dropped() -> None:
    path = Path.from_points([(0.0, 0.0), (0.0, 0.0), (3.0, 0.0), (3.0, 0.0)])
    assert path.length == pytest.approx(3.0)
    np.testing.assert_allclose(path.xy[:, 0], [0.0, 1.0, 2.0, 3.0])
    assert np.all(np.isfinite(path.heading))


def test_short_two_point_path() -> None:
    path = Path.from_points([(0.0, 0.0), (0.5, 0.0)])
    assert len(path.s) == 2
    np.testing.assert_allclose(path.heading, 0.0)
    np.testing.assert_allclose(path.curvature, 0.0)


@pytest.mark.parametrize("points", [[(1.0, 2.0), (1.0, 2.0)], [(1.0, 2.0)]])
def test_degenerate_input_gives_a_tiny_finite_path(points: list[tuple[float, float]]) -> None:
    path = Path.from_points(points)
    assert len(path.s) == 2
    assert path.length == pytest.approx(1e-3)
    np.testing.assert_allclose(path.xy[0], (1.0, 2.0))
    assert np.all(np.isfinite(path.xy)) and np.all(np.isfinite(path.heading))
    np.testing.assert_allclose(path.curvature, 0.0)
    assert path.project(1.0, 3.0) == (0, pytest.approx(1.0))


# --- project / ahead ----------------------------------------------------------------------


def test_project_signed_offset_left_is_positive_heading_east() -> None:
    path = Path.from_points([(0.0, 0.0), (50.0, 0.0)])
    assert path.project(10.3, 2.0) == (10, pytest.approx(2.0))
    assert path.project(10.3, -2.0) == (10, pytest.approx(-2.0))
    assert path.project(24.6, 0.0) == (25, pytest.approx(0.0))


def test_project_signed_offset_left_is_positive_heading_north() -> None:
    path = Path.from_points([(0.0, 0.0), (0.0, 50.0)])
    i, offset = path.project(-3.0, 20.0)  # west of a northbound path: left
    assert i == 20
    assert offset == pytest.approx(3.0)
    assert path.project(3.0, 20.0)[1] == pytest.approx(-3.0)


def test_project_on_arc_inside_is_left_for_counter_clockwise() -> None:
    ccw, cw = _arc(True), _arc(False)
    q = (20.0 * math.cos(math.pi / 4.0), 20.0 * math.sin(math.pi / 4.0))  # 5 m inside, 45 deg
    i, offset = ccw.project(*q)
    assert offset == pytest.approx(5.0, abs=0.05)
    assert abs(ccw.s[i] - R * math.pi / 4.0) <= 1.0
    assert cw.project(*q)[1] == pytest.approx(-5.0, abs=0.05)


def test_project_searches_only_the_window_around_the_hint() -> None:
    path = Path.from_points([(0.0, 0.0), (100.0, 0.0)])
    assert path.project(40.0, 0.0, hint=0, window=10)[0] == 9  # clipped to [0, 10)
    assert path.project(40.0, 0.0, hint=35, window=10)[0] == 40
    assert path.project(40.0, 0.0, hint=95, window=10)[0] == 85  # clipped to [85, 100]


def test_ahead_returns_every_step_th_point_over_the_distance() -> None:
    path = Path.from_points([(0.0, 0.0), (50.0, 0.0)])
    assert path.ahead(10, 5.0) == [(10.0, 0.0), (12.0, 0.0), (14.0, 0.0)]
    assert path.ahead(10, 5.0, step=1) == [(float(x), 0.0) for x in range(10, 16)]
    assert path.ahead(48, 10.0) == [(48.0, 0.0), (50.0, 0.0)]  # stops at the end
    assert all(isinstance(v, float) for p in path.ahead(0, 3.0) for v in p)


# --- boxes --------------------------------------------------------------------------------


def test_box_corners_axis_aligned_and_rotated() -> None:
    assert box_corners(0.0, 0.0, 0.0, 4.0, 2.0) == [
        (2.0, 1.0),
        (-2.0, 1.0),
        (-2.0, -1.0),
        (2.0, -1.0),
    ]
    rotated = box_corners(10.0, 5.0, math.pi / 2.0, 4.0, 2.0)  # pointing north
    expected = [(9.0, 7.0), (9.0, 3.0), (11.0, 3.0), (11.0, 7.0)]
    for (x, y), (ex, ey) in zip(rotated, expected, strict=True):
        assert (x, y) == (pytest.approx(ex), pytest.approx(ey))


@pytest.mark.parametrize(
    ("dx", "overlap"),
    [(3.0, True), (4.0, True), (4.01, False), (10.0, False), (-3.9, True), (-4.1, False)],
)
def test_convex_overlap_axis_aligned_boxes(dx: float, overlap: bool) -> None:
    a = box_corners(0.0, 0.0, 0.0, 4.0, 2.0)
    b = box_corners(dx, 0.0, 0.0, 4.0, 2.0)
    assert convex_overlap(a, b) is overlap  # touching (dx = 4) counts as overlap
    assert convex_overlap(b, a) is overlap


def test_convex_overlap_lateral_separation() -> None:
    a = box_corners(0.0, 0.0, 0.0, 4.0, 2.0)
    assert convex_overlap(a, box_corners(0.0, 1.9, 0.0, 4.0, 2.0))
    assert not convex_overlap(a, box_corners(0.0, 2.1, 0.0, 4.0, 2.0))


def test_convex_overlap_rotated_diamond() -> None:
    a = box_corners(0.0, 0.0, 0.0, 4.0, 2.0)
    tip = math.sqrt(2.0)  # a 2 x 2 square rotated 45 deg reaches sqrt(2) from its centre
    assert convex_overlap(a, box_corners(2.0 + tip - 0.1, 0.0, math.pi / 4.0, 2.0, 2.0))
    assert not convex_overlap(a, box_corners(2.0 + tip + 0.1, 0.0, math.pi / 4.0, 2.0, 2.0))


def test_convex_overlap_uses_rotated_axes_not_bounding_boxes() -> None:
    # two long thin diagonal boxes side by side: their axis-aligned bounding boxes overlap,
    # but they are 4.24 m apart across their own axis
    a = box_corners(0.0, 0.0, math.pi / 4.0, 10.0, 1.0)
    b = box_corners(3.0, -3.0, math.pi / 4.0, 10.0, 1.0)
    assert not convex_overlap(a, b)
    assert convex_overlap(a, box_corners(0.5, -0.5, math.pi / 4.0, 10.0, 1.0))  # 0.71 m apart


# --- polygons -----------------------------------------------------------------------------

SQUARE = [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)]
L_SHAPE = [(0.0, 0.0), (10.0, 0.0), (10.0, 4.0), (4.0, 4.0), (4.0, 10.0), (0.0, 10.0)]


@pytest.mark.parametrize(
    ("p", "q", "hit"),
    [
        ((-5.0, 5.0), (15.0, 5.0), True),  # straight through
        ((-5.0, 15.0), (15.0, 15.0), False),  # above it
        ((-5.0, 5.0), (5.0, 5.0), True),  # ends inside: crosses one edge
        ((2.0, 2.0), (8.0, 8.0), False),  # wholly inside: crosses no edge
        ((-5.0, -5.0), (-1.0, 20.0), False),  # beside it
        ((-2.0, 8.0), (8.0, -2.0), True),  # cuts off the corner at the origin
        ((5.0, -5.0), (5.0, 15.0), True),  # vertical through
    ],
)
def test_segment_hits_polygon(p: tuple, q: tuple, hit: bool) -> None:
    assert segment_hits_polygon(p, q, SQUARE) is hit
    assert segment_hits_polygon(q, p, SQUARE) is hit


@pytest.mark.parametrize(
    ("x", "y", "inside"),
    [(5.0, 5.0, True), (15.0, 5.0, False), (-0.1, 5.0, False), (5.0, 10.1, False)],
)
def test_point_in_square(x: float, y: float, inside: bool) -> None:
    assert point_in_polygon(x, y, SQUARE) is inside


@pytest.mark.parametrize(
    ("x", "y", "inside"),
    [(2.0, 7.0, True), (7.0, 2.0, True), (7.0, 7.0, False), (2.0, 2.0, True), (11.0, 2.0, False)],
)
def test_point_in_concave_polygon(x: float, y: float, inside: bool) -> None:
    assert point_in_polygon(x, y, L_SHAPE) is inside


# --- Obstacles ----------------------------------------------------------------------------

BUILDING = [(20.0, 20.0), (40.0, 20.0), (40.0, 40.0), (20.0, 40.0)]


@pytest.fixture(scope="module")
def block() -> Obstacles:
    return Obstacles.of([BUILDING])


def test_visible_is_false_through_a_building_and_true_beside_it(block: Obstacles) -> None:
    eye = (0.0, 30.0)
    targets = np.array(
        [
            (60.0, 30.0),  # behind the building, straight through it
            (60.0, 75.0),  # past its north-west corner: at x = 20 the line is at y = 45
            (15.0, 30.0),  # in front of it
            (30.0, 5.0),  # south of it: at x = 20 the line is at y = 13.3
            (30.0, 50.0),  # north of it: at x = 20 the line is at y = 43.3
            (30.0, 30.0),  # inside it
        ]
    )
    np.testing.assert_array_equal(
        block.visible(eye, targets), [False, True, True, True, True, False]
    )
    assert block.blocks(eye, (60.0, 30.0))
    assert not block.blocks((0.0, 45.0), (60.0, 45.0))  # a parallel street 5 m north of it
    assert not block.blocks((0.0, 15.0), (60.0, 15.0))  # ... and 5 m south of it


def test_visible_diagonal_through_the_building(block: Obstacles) -> None:
    assert block.blocks((0.0, 0.0), (60.0, 60.0))
    assert not block.blocks((0.0, 0.0), (60.0, 10.0))


def test_visible_with_no_targets(block: Obstacles) -> None:
    assert block.visible((0.0, 0.0), np.zeros((0, 2))).shape == (0,)


def test_occupied_inside_and_outside(block: Obstacles) -> None:
    points = np.array(
        [(30.0, 30.0), (21.0, 39.0), (10.0, 10.0), (45.0, 30.0), (-100.0, -100.0), (1e3, 1e3)]
    )
    np.testing.assert_array_equal(block.occupied(points), [True, True, False, False, False, False])


def test_two_buildings(block: Obstacles) -> None:
    two = Obstacles.of([BUILDING, [(60.0, 0.0), (80.0, 0.0), (80.0, 20.0), (60.0, 20.0)]])
    np.testing.assert_array_equal(
        two.occupied(np.array([(30.0, 30.0), (70.0, 10.0), (50.0, 10.0)])), [True, True, False]
    )
    assert two.blocks((50.0, 10.0), (90.0, 10.0))
    assert not block.blocks((50.0, 10.0), (90.0, 10.0))


def test_empty_obstacles_see_everything() -> None:
    empty = Obstacles.of([])
    targets = np.array([(60.0, 30.0), (-5.0, 3.0), (30.0, 30.0)])
    np.testing.assert_array_equal(empty.visible((0.0, 30.0), targets), [True, True, True])
    np.testing.assert_array_equal(empty.occupied(targets), [False, False, False])
    assert not empty.blocks((0.0, 0.0), (100.0, 100.0))
    assert empty.visible((0.0, 0.0), np.zeros((0, 2))).shape == (0,)


def _every_sample_clear(block: Obstacles, eye: tuple[float, float], targets: list) -> list[bool]:
    """The reference: test every sample of every sight line (the march may skip some)."""
    from asildrive.world.geometry import GRID_M, SIGHT_STEP_M

    ox, oy = block.origin
    h, w = block.grid.shape
    sx, sy = (eye[0] - ox) / GRID_M, (eye[1] - oy) / GRID_M
    deltas = [((x - ox) / GRID_M - sx, (y - oy) / GRID_M - sy) for x, y in targets]
    steps = int(math.sqrt(max(dx * dx + dy * dy for dx, dy in deltas)) * GRID_M / SIGHT_STEP_M) + 2
    out = []
    for dx, dy in deltas:
        cells = [
            (int(sx + dx * f), int(sy + dy * f)) for f in np.linspace(0.0, 1.0, steps).tolist()
        ]
        out.append(not any(0 <= ix < w and 0 <= iy < h and block.grid[iy, ix] for ix, iy in cells))
    return out


def test_sight_march_agrees_with_testing_every_sample() -> None:
    rng = np.random.default_rng(5)
    seen = []
    for _ in range(20):
        boxes = []
        for _ in range(6):
            x, y = rng.uniform(0, 80, 2)
            bw, bh = rng.uniform(1, 15, 2)
            boxes.append([(x, y), (x + bw, y), (x + bw, y + bh), (x, y + bh)])
        block = Obstacles.of(boxes)
        eye = tuple(rng.uniform(-5, 95, 2))
        targets = [tuple(p) for p in rng.uniform(-5, 95, (15, 2))]
        clear = block.sight_clear(eye, targets)
        assert clear == _every_sample_clear(block, eye, targets)
        seen += clear
    assert 0.2 < sum(seen) / len(seen) < 0.9  # both blocked and clear lines were drawn
