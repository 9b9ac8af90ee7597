"""SUMO tools, OpenDRIVE import of CARLA's Town02 and one-line errors for bad inputs."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

sumolib = pytest.importorskip("sumolib")

from asildrive.world.base import WorldError  # noqa: E402
from asildrive.world.sumo import netbuild  # noqa: E402

TOWN02 = Path(__file__).parents[3] / ".." / "shared" / "maps" / "Town02.xodr"


def one_line(exc: pytest.ExceptionInfo) -> str:
    message = str(exc.value)
    assert message and "\n" not in message and "Traceback" not in message
    return message


def test_sumo_binaries_are_found() -> None:
    for tool in ("netconvert", "sumo"):
        path = netbuild.sumo_binary(tool)
        assert path.is_file() and os.access(path, os.X_OK)


def test_missing_tool_says_how_to_install() -> None:
    with pytest.raises(netbuild.SumoMissingError) as exc:
        netbuild.sumo_binary("no-such-sumo-tool")
    assert "pip install eclipse-sumo libsumo" in one_line(exc)
    assert issubclass(netbuild.SumoMissingError, RuntimeError)
    assert issubclass(netbuild.WorldError, ValueError)


def test_town_paths_exist() -> None:
    for path in (netbuild.town_net(), netbuild.town_polygons(), netbuild.town_additionals()):
        assert path.is_file() and path.parent == netbuild.TOWN_DIR
    netbuild.check_net(netbuild.town_net())


@pytest.mark.skipif(not TOWN02.is_file(), reason=f"CARLA Town02.xodr not found at {TOWN02}")
def test_import_carla_town02(tmp_path: Path) -> None:
    out = netbuild.import_opendrive(TOWN02, tmp_path / "sub" / "town02.net.xml")
    netbuild.check_net(out)
    net = sumolib.net.readNet(str(out), withInternal=True, withPedestrianConnections=True)
    assert len(net.getTrafficLights()) >= 10
    edges = net.getEdges(withInternal=True)
    roads = [e for e in edges if e.getFunction() == ""]
    sidewalks = [
        e for e in roads if any(ln.getPermissions() == {"pedestrian"} for ln in e.getLanes())
    ]
    assert len(roads) >= 20 and len(sidewalks) >= len(roads) // 2
    assert sum(e.getFunction() == "crossing" for e in edges) >= 10


def test_missing_opendrive_file(tmp_path: Path) -> None:
    with pytest.raises(WorldError) as exc:
        netbuild.import_opendrive(tmp_path / "nope.xodr", tmp_path / "out.net.xml")
    assert one_line(exc).startswith("no such OpenDRIVE file: ")


def test_garbage_opendrive_file(tmp_path: Path) -> None:
    garbage = tmp_path / "garbage.xodr"
    garbage.write_bytes(os.urandom(4096))
    with pytest.raises(WorldError) as exc:
        netbuild.import_opendrive(garbage, tmp_path / "out.net.xml")
    assert "not an OpenDRIVE file" in one_line(exc)


def test_netconvert_failure_reports_its_error(tmp_path: Path) -> None:
    empty = tmp_path / "empty.xodr"
    empty.write_text("<OpenDRIVE/>\n")
    with pytest.raises(WorldError) as exc:
        netbuild.import_opendrive(empty, tmp_path / "out.net.xml")
    message = one_line(exc)
    assert message.startswith("netconvert failed") and "Error:" in message


def test_check_net_rejects_bad_files(tmp_path: Path) -> None:
    with pytest.raises(WorldError) as exc:
        netbuild.check_net(tmp_path / "missing.net.xml")
    assert one_line(exc).startswith("no such SUMO network: ")
    garbage = tmp_path / "garbage.net.xml"
    garbage.write_bytes(os.urandom(2048))
    with pytest.raises(WorldError) as exc:
        netbuild.check_net(garbage)
    assert "not a SUMO network" in one_line(exc)
    with pytest.raises(WorldError) as exc:
        netbuild.check_net(netbuild.town_polygons())
    assert "not a SUMO network (root element <additional>)" in one_line(exc)


def test_module_entry_builds_into_folder(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    assert netbuild.main(["--out", str(tmp_path)]) == 0
    assert capsys.readouterr().out.strip() == str(tmp_path / "town.net.xml")
    netbuild.check_net(tmp_path / "town.net.xml")
