"""Routes on SUMO networks (issue 14): a route's roads from its turns, one-line errors where a
turn does not exist, the generator's coverage, and the shipped sets resolve on their networks."""

from __future__ import annotations

from pathlib import Path

import pytest

from asildrive.messages import Turn
from asildrive.world.factory import network_file
from asildrive.world.route import Route, RouteError, load_route_set
from asildrive.world.sumo.routegen import MIN_JUNCTIONS, ROUTE_HAZARDS, generate_routes
from asildrive.world.sumo.routeplan import plan_route
from asildrive.world.weather import WEATHER_FAMILIES, weather_family

XODR = Path(__file__).resolve().parents[3] / ".." / "shared" / "maps" / "Town02.xodr"

_TURNS = (Turn.STRAIGHT, Turn.LEFT, Turn.STRAIGHT)
_ROUTE = Route("x", "town", "dev", "e_c1_c2", _TURNS, "ClearNoon")


def test_turns_give_the_roads(world) -> None:
    plan = plan_route(world.network, _ROUTE)
    assert plan.roads[:4] == ("e_c1_c2", "e_c2_e1", "e_e1_n2", "e_n2_n1")
    assert [t for _, _, t in plan.junctions] == ["straight", "left", "straight"]
    assert plan.junctions[0][1] == "traffic_light"
    assert 200.0 < plan.length_m < 400.0 and abs(plan.speed_limit_mps - 8.33) < 0.01
    steps = [
        ((x2 - x1) ** 2 + (y2 - y1) ** 2) ** 0.5
        for (x1, y1), (x2, y2) in zip(plan.points, plan.points[1:], strict=False)
    ]
    assert max(steps) < 1.5  # the route's line is dense enough for route completion


def test_a_turn_that_does_not_exist_names_the_choices(world) -> None:
    bad = Route("x", "town", "dev", "e_c1_c2", (*_TURNS, Turn.RIGHT), "ClearNoon", source="f:3")
    with pytest.raises(RouteError, match=r"f:3: route x: no right turn .* \(choose from: left"):
        plan_route(world.network, bad)
    with pytest.raises(RouteError, match="no road 'nowhere'"):
        plan_route(world.network, Route("x", "town", "dev", "nowhere", (), "ClearNoon"))


def test_the_generator_is_seeded_and_covers_the_town(world) -> None:
    net = world.network
    routes = generate_routes(net, 12, 5, "town")
    assert routes == generate_routes(net, 12, 5, "town")
    assert routes != generate_routes(net, 12, 6, "town")
    _check_set(net, routes)


def _check_set(net, routes) -> None:
    controlled = {
        net.junction_of(e)
        for e in net.road_edges
        for x in net.exits(e)
        if x.control.value in ("traffic_light", "stop")
    }
    crossed = set()
    for r in routes:
        plan = plan_route(net, r)
        assert 300.0 <= plan.length_m <= 2000.0 and len(r.turns) >= MIN_JUNCTIONS
        crossed |= {j for j, c, _ in plan.junctions if c in ("traffic_light", "stop")}
        assert all(h.road in plan.roads[1:-1] for h in r.hazards)
    assert crossed == controlled
    assert {weather_family(r.weather) for r in routes} == set(WEATHER_FAMILIES)
    assert {r.split for r in routes} == {"dev", "test"}


def test_the_shipped_town_set_resolves_and_covers(world) -> None:
    routes = load_route_set("town").routes
    _check_set(world.network, routes)
    assert {h.kind for r in routes for h in r.hazards} == set(ROUTE_HAZARDS)
    for half in ("dev", "test"):
        kinds = {h.kind for r in routes if r.split == half for h in r.hazards}
        assert len(kinds) >= 6, (half, kinds)


@pytest.mark.skipif(not XODR.exists(), reason=f"{XODR} is absent (never committed)")
def test_the_shipped_town02_set_resolves_and_covers(tmp_path: Path) -> None:
    from asildrive.world.factory import make_world

    routes = load_route_set("town02").routes
    world = make_world(net=network_file("town02", XODR, tmp_path))
    _check_set(world.network, routes)
    assert len({h.kind for r in routes for h in r.hazards}) >= 6


def test_town02_without_its_map_is_one_line(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.delenv("ASILDRIVE_TOWN02", raising=False)
    with pytest.raises(RouteError, match=r"give --town02 FILE\.xodr or set ASILDRIVE_TOWN02"):
        network_file("town02", None, tmp_path)
