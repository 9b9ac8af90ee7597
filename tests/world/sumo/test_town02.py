"""The paper's real Town02 (CARLA's OpenDRIVE, imported): the layout-independent scenarios run."""

from __future__ import annotations

from pathlib import Path

import pytest

from asildrive.drivers import StackDriver
from asildrive.episode import run_episode
from asildrive.world.scenario import load_scenario

XODR = Path(__file__).resolve().parents[3] / ".." / "shared" / "maps" / "Town02.xodr"

pytestmark = pytest.mark.skipif(
    not XODR.exists(),
    reason=f"{XODR} is absent (CARLA's Town02 is read from ../shared/maps and never committed)",
)


@pytest.fixture(scope="module")
def town02(tmp_path_factory):
    from asildrive.world.factory import make_world
    from asildrive.world.sumo.netbuild import import_opendrive

    net = import_opendrive(XODR, tmp_path_factory.mktemp("town02") / "Town02.net.xml")
    return make_world(net=net)


@pytest.mark.parametrize(
    "name",
    [
        "red_light_heavy_rain",
        "pedestrian_crosswalk",
        "lead_vehicle_emergency_brake",
        "following_in_storm",
        "night_cyclist",
        "sensor_dropout",
    ],
)
def test_layout_independent_scenarios_run_on_town02(town02, tmp_path: Path, name: str) -> None:
    summary = run_episode(
        town02, StackDriver(), None, load_scenario(name, 1), 1, out_dir=tmp_path
    ).summary
    assert summary["hazard"]["present"], summary["hazard"]
    assert summary["collisions"]["total"] == 0 and summary["red_light_violations"] == 0
    assert summary["distance_m"] > 20.0
