"""OpenSCENARIO: every named scenario round-trips through export and import to the same episode;
a hand-written file imports and runs; malformed files get one line naming file and element."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from asildrive.cli import app
from asildrive.drivers import StackDriver
from asildrive.episode import run_episode
from asildrive.world.factory import export_map
from asildrive.world.scenario import load_scenario, scenario_names
from asildrive.world.xosc.read import XoscError, import_scenario, read_xosc
from asildrive.world.xosc.write import export_scenario
from support import read_trace, untimed

HERE = Path(__file__).parent
HAND_WRITTEN = HERE / "hand_written_lead_brake.xosc"
NAMED = [n for n in scenario_names() if n != "random"]
RUNNER = CliRunner()
STEPS = 200  # 10 s: every template's hazard has begun by then


def _strip(source: Path, target: Path) -> None:
    """What the importer may not read: Properties, the header's description, comments."""
    from lxml import etree

    tree = etree.parse(str(source), etree.XMLParser(remove_comments=True))
    for element in list(tree.iter("Properties")):
        element.getparent().remove(element)
    tree.find("FileHeader").set("description", "")
    tree.write(str(target), xml_declaration=True, encoding="utf-8")


def _drive(world, scenario: str, seed: int, folder: Path) -> tuple[dict, list[dict]]:
    sc = load_scenario(scenario, seed)
    result = run_episode(world, StackDriver(), None, sc, seed, out_dir=folder, steps=STEPS)
    return result.summary, untimed(read_trace(folder))


@pytest.mark.slow
@pytest.mark.parametrize("name", NAMED)
def test_a_named_scenario_round_trips_to_the_same_episode(world, tmp_path: Path, name: str):
    seed = 4
    written = export_scenario(name, seed, tmp_path / "exported.xosc")
    assert Path(written["xodr"]).stat().st_size > 10_000  # netconvert's OpenDRIVE of the town
    _strip(tmp_path / "exported.xosc", tmp_path / "stripped.xosc")
    data, _ = import_scenario(tmp_path / "stripped.xosc")
    (tmp_path / "imported.yaml").write_text(yaml.safe_dump(data, sort_keys=False))
    assert "network" not in data  # the town, recognised by its OpenDRIVE export
    original, trace = _drive(world, name, seed, tmp_path / "original")
    imported, back = _drive(world, str(tmp_path / "imported.yaml"), seed, tmp_path / "imported")
    assert back == trace
    assert imported["hazard"]["kind"] == original["hazard"]["kind"]
    assert data["category"] == load_scenario(name, seed).category.value


def test_the_exported_file_is_valid_openscenario_1_3(tmp_path: Path) -> None:
    export_scenario("following_in_storm", 1, tmp_path / "storm.xosc")
    root = read_xosc(tmp_path / "storm.xosc")  # validated against the 1.3 schema
    assert root.find("FileHeader").get("revMinor") == "3"
    assert root.find("RoadNetwork/LogicFile").get("filepath") == "storm.xodr"
    keyframes = root.findall(".//Story//EnvironmentAction")
    assert len(keyframes) == 2  # the storm: its start and its end


@pytest.fixture()
def hand_written(tmp_path: Path) -> Path:
    """The hand-written file beside the town's OpenDRIVE export (its LogicFile)."""
    shutil.copy(HAND_WRITTEN, tmp_path / HAND_WRITTEN.name)
    export_map(None, tmp_path / "town.xodr")
    return tmp_path / HAND_WRITTEN.name


def test_a_hand_written_file_imports_and_runs(world, hand_written: Path) -> None:
    data, notes = import_scenario(hand_written)
    assert data["hazard"] == {"kind": "lead_brake", "gap_m": 20.6, "at_s": 3.0, "decel_mps2": 6.0}
    assert data["ego"] == {"speed_kmh": 19.8, "start_edge": "e_s1_c1"}
    assert data["weather"] == "ClearNoon" and data["steps"] == 240
    assert data["category"] == "emergency"
    assert any("reads as the preset ClearNoon" in n for n in notes)  # not exact: said so
    path = hand_written.with_suffix(".yaml")
    path.write_text(yaml.safe_dump(data))
    summary, trace = _drive(world, str(path), 1, hand_written.parent / "run")
    assert summary["hazard"]["kind"] == "lead_brake" and summary["hazard"]["present"]
    assert summary["collisions"]["total"] == 0
    assert len(trace) == STEPS


def test_scenario_import_writes_yaml_that_run_reads(hand_written: Path) -> None:
    out = hand_written.parent / "imported" / "lead.yaml"
    result = RUNNER.invoke(app, ["scenario", "import", str(hand_written), "--out", str(out)])
    assert result.exit_code == 0, result.output
    loaded = load_scenario(str(out))
    assert loaded.hazard == "lead_brake" and loaded.start_edge == "e_s1_c1"
    assert "note:" in result.stderr


def _broken(tmp_path: Path, old: str, new: str) -> Path:
    path = tmp_path / "broken.xosc"
    text = HAND_WRITTEN.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))
    export_map(None, tmp_path / "town.xodr")
    return path


@pytest.mark.parametrize(
    ("old", "new", "says"),
    [
        ("</Storyboard>", "</Storybord>", "malformed XML"),  # not well-formed
        ('value="5.5"', 'velocity="5.5"', "<AbsoluteTargetSpeed>: not valid OpenSCENARIO 1.2"),
        (
            '<WorldPosition x="66.75" y="45.0" z="0" h="1.5708"/>',
            '<LanePosition roadId="1" laneId="-1" s="10" offset="0"/>',
            "<LanePosition>: outside the subset",
        ),
        ('name="hero"', 'name="car1"', "<Entities>: no ego"),
        (
            'vehicleCategory="car">\n        <ParameterDeclarations/>\n        <BoundingBox>\n'
            '          <Center x="1.5"',
            'vehicleCategory="truck">\n        <ParameterDeclarations/>'
            '\n        <BoundingBox>\n          <Center x="1.5"',
            "<Vehicle>: outside the subset",
        ),
        ('filepath="town.xodr"', 'filepath="missing.xodr"', "<LogicFile>: no such OpenDRIVE"),
    ],
)
def test_a_malformed_file_is_one_line_naming_file_and_element(
    tmp_path: Path, old: str, new: str, says: str
) -> None:
    path = _broken(tmp_path, old, new)
    with pytest.raises(XoscError) as error:
        import_scenario(path)
    message = str(error.value)
    assert "\n" not in message and says in message, message
    assert message.startswith(f"{path}:")


def test_the_cli_exits_2_on_a_malformed_file(tmp_path: Path) -> None:
    path = _broken(tmp_path, "</Storyboard>", "</Storybord>")
    result = RUNNER.invoke(app, ["scenario", "import", str(path)])
    assert result.exit_code == 2
    err = result.stderr.strip()
    assert len(err.splitlines()) == 1 and str(path) in err and "Traceback" not in result.output


@pytest.mark.slow
def test_a_random_scenario_round_trips_with_its_category_given(world, tmp_path: Path) -> None:
    """A random world (drawn storm times and fault windows: exact in the file) comes back as
    the same episode; its category is nominal by definition, which the content cannot say."""
    seed = 23  # a storm rolls in
    assert load_scenario("random", seed).storm is not None
    export_scenario("random", seed, tmp_path / "random.xosc")
    _strip(tmp_path / "random.xosc", tmp_path / "stripped.xosc")
    data, _ = import_scenario(tmp_path / "stripped.xosc", category="nominal")
    (tmp_path / "random.yaml").write_text(yaml.safe_dump(data, sort_keys=False))
    _, trace = _drive(world, "random", seed, tmp_path / "original")
    _, back = _drive(world, str(tmp_path / "random.yaml"), seed, tmp_path / "imported")
    assert back == trace
