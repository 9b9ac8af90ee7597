"""Route files (issue 14): the shipped sets load, selections by set and split, and every
mistake is one line naming the file, the line and the choices."""

from __future__ import annotations

from pathlib import Path

import pytest

from asildrive.messages import Turn
from asildrive.world.route import RouteError, load_route_set, route_set_names, select_routes

GOOD = """schema: asildrive.routes/1
network: town
routes:
  - name: a
    split: dev
    start: e_c1_c2
    turns: [straight, left, straight]
    weather: ClearNoon
  - name: b
    split: test
    start: e_c1_c2
    turns: [straight, left, straight]
    weather: WetNight
    hazards: [{kind: red_light, road: e_c2_e1, trigger_m: 50}]
"""


def _file(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "r.yaml"
    path.write_text(text)
    return path


def test_shipped_sets_and_splits() -> None:
    assert {"town", "town02"} <= set(route_set_names())
    town = load_route_set("town")
    assert len(town.routes) >= 20 and town.network == "town"
    dev, test = town.split("dev"), town.split("test")
    assert len(dev) == len(test) == len(town.routes) // 2
    assert [r.name for r in select_routes(["town:test"])] == [r.name for r in test]


def test_a_file_with_a_hazard(tmp_path: Path) -> None:
    routes = select_routes([f"{_file(tmp_path, GOOD)}:test"])
    assert [r.name for r in routes] == ["b"]
    (hazard,) = routes[0].hazards
    assert hazard.kind == "red_light" and hazard.road == "e_c2_e1"
    assert hazard.params["trigger_m"] == 50.0
    assert routes[0].turns == (Turn.STRAIGHT, Turn.LEFT, Turn.STRAIGHT)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (
            ("split: test", "split: eval"),
            r"r.yaml:9: unknown split 'eval' \(choose from: dev, test",
        ),
        (("[straight, left, straight]\n    weather: W", "[up]\n    weather: W"), r":9: turns"),
        (("WetNight", "Drizzle"), r":9: unknown weather preset 'Drizzle' \(choose from: ClearNoon"),
        (("kind: red_light", "kind: ufo"), r":9: unknown hazard 'ufo' \(choose from: lead_brake"),
        (("trigger_m", "range_m"), r"unknown red_light hazard key 'range_m' \(valid: road, trig"),
        (("asildrive.routes/1", "v0"), r"schema must be 'asildrive.routes/1'"),
        (("    weather: ClearNoon", "    weather: ClearNoon\n    color: red"), r"key 'color'"),
    ],
)
def test_mistakes_name_file_line_and_choices(tmp_path: Path, change, message) -> None:
    with pytest.raises(RouteError, match=message):
        select_routes([str(_file(tmp_path, GOOD.replace(*change)))])


def test_unknown_sets_and_malformed_files(tmp_path: Path) -> None:
    with pytest.raises(
        RouteError, match=r"unknown route set 'nowhere' \(choose from: town, town02"
    ):
        select_routes(["nowhere"])
    with pytest.raises(RouteError, match=r"unknown split 'eval'"):
        select_routes(["town:eval"])
    with pytest.raises(RouteError, match=r"r.yaml:\d+: malformed YAML"):
        select_routes([str(_file(tmp_path, "schema: [\nnetwork: town\n"))])
    with pytest.raises(RouteError, match="route names given twice: town_00"):
        select_routes(["town", "town:dev"])
