"""SUMO road networks: the shipped Town02-like town and imports of CARLA OpenDRIVE towns.

The town is kept as plain-XML sources in ``maps/town`` (nodes, edges, a netconvert
configuration, building polygons, parking areas) plus the generated ``town.net.xml``.
``python -m asildrive.world.sumo.netbuild`` regenerates the committed net from the sources.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

from asildrive.errors import UserError
from asildrive.world.base import WorldError

__all__ = [
    "TOWN_DIR",
    "SumoMissingError",
    "WorldError",
    "build_town",
    "check_net",
    "import_opendrive",
    "sumo_binary",
    "town_additionals",
    "town_net",
    "town_polygons",
]

TOWN_DIR = Path(__file__).resolve().parent / "maps" / "town"
TOWN_CONFIG = TOWN_DIR / "town.netccfg"
TOWN_NET_NAME = "town.net.xml"
NETCONVERT_TIMEOUT_S = 300.0
INSTALL_HINT = "pip install eclipse-sumo libsumo"

# What an imported map lacks for a SUMO world is guessed: sidewalks where the map has none,
# crossings at junctions, signals grouped into traffic lights.
# fmt: off
GUESSES = (
    "--sidewalks.guess", "true",
    "--crossings.guess", "true",
    "--tls.guess-signals", "true",
    "--tls.default-type", "static",
    "--junctions.corner-detail", "5",
    "--default.lanewidth", "3.5",
    "--default.sidewalk-width", "2.0",
)
# a CARLA OpenDRIVE town: its coordinates kept
OPENDRIVE_OPTIONS = (
    *GUESSES, "--opendrive.internal-shapes", "true", "--offset.disable-normalization", "true"
)
# an OpenStreetMap extract: its own sidewalk tags where it has them
OSM_OPTIONS = ("--osm.sidewalks", "true", *GUESSES, "--geometry.remove", "true")
# fmt: on


class SumoMissingError(UserError, RuntimeError):
    """SUMO (netconvert, sumo) is not installed."""


def _sumo_homes() -> list[Path]:
    homes = []
    try:
        import sumo  # the eclipse-sumo wheel

        homes.append(Path(sumo.SUMO_HOME))
    except ImportError:
        pass
    if os.environ.get("SUMO_HOME"):
        homes.append(Path(os.environ["SUMO_HOME"]))
    return homes


def sumo_binary(name: str) -> Path:
    """Path of the SUMO tool ``name`` (netconvert, sumo, ...): the eclipse-sumo wheel, then PATH."""
    for home in _sumo_homes():
        candidate = home / "bin" / name
        if candidate.is_file():
            return candidate
    found = shutil.which(name)
    if found:
        return Path(found)
    raise SumoMissingError(f"SUMO tool '{name}' not found; install SUMO with: {INSTALL_HINT}")


def _tool_env(binary: Path) -> dict[str, str]:
    """Environment for a SUMO tool: SUMO_HOME and its PROJ data (silences proj.db warnings)."""
    env = dict(os.environ)
    home = binary.resolve().parent.parent
    if (home / "data").is_dir():
        env.setdefault("SUMO_HOME", str(home))
    proj = Path(env.get("SUMO_HOME", home)) / "data" / "proj"
    if proj.is_dir() and not env.get("PROJ_LIB"):
        env["PROJ_LIB"] = str(proj)
    return env


def _first_error(text: str) -> str:
    for line in text.splitlines():
        if line.strip().startswith("Error:"):
            return line.strip()
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    return lines[-1] if lines else "no output"


def _netconvert(args: list[str], cwd: Path | None = None) -> None:
    """Run netconvert; a failure becomes a one-line WorldError with its first 'Error:' line."""
    _run_tool("netconvert", args, cwd)


def _run_tool(tool: str, args: list[str], cwd: Path | None = None) -> None:
    """Run a SUMO tool; a failure becomes a one-line WorldError with its first 'Error:' line."""
    binary = sumo_binary(tool)
    try:
        proc = subprocess.run(
            [str(binary), *args],
            cwd=cwd,
            env=_tool_env(binary),
            capture_output=True,
            text=True,
            errors="replace",
            timeout=NETCONVERT_TIMEOUT_S,
            check=False,
        )
    except subprocess.TimeoutExpired:
        raise WorldError(f"{tool} took longer than {NETCONVERT_TIMEOUT_S:.0f} s") from None
    if proc.returncode != 0:
        detail = _first_error(proc.stderr + "\n" + proc.stdout)
        raise WorldError(f"{tool} failed ({proc.returncode}): {detail}")


def _root_tag(path: Path) -> str:
    """Tag of the XML root element, or '' for a file that is not XML."""
    try:
        for _, elem in ET.iterparse(path, events=("start",)):
            return elem.tag
    except (ET.ParseError, UnicodeDecodeError, OSError):
        return ""
    return ""


def town_net() -> Path:
    """The committed Town02-like SUMO network."""
    return TOWN_DIR / TOWN_NET_NAME


def town_polygons() -> Path:
    """Building blocks and parks of the town (SUMO polygon file)."""
    return TOWN_DIR / "town.poly.xml"


def town_additionals() -> Path:
    """Parking areas of the town (SUMO additional file)."""
    return TOWN_DIR / "town.add.xml"


def _normalise_header(net: Path) -> None:
    """Drop netconvert's timestamp and source folder so that a rebuild gives the same bytes."""
    text = net.read_text(encoding="utf-8")
    text = re.sub(r"<!-- generated on \S+ by", "<!-- generated by", text, count=1)
    text = text.replace(f'value="{TOWN_DIR}{os.sep}', 'value="')
    net.write_text(text, encoding="utf-8")


def build_town(out_dir: Path | None = None) -> Path:
    """Run netconvert on the town sources; write to ``out_dir`` (default: the committed net)."""
    out = Path(out_dir) if out_dir is not None else TOWN_DIR
    out.mkdir(parents=True, exist_ok=True)
    _netconvert(["-c", str(TOWN_CONFIG), "--output-file", TOWN_NET_NAME], cwd=out)
    net = out / TOWN_NET_NAME
    _normalise_header(net)
    return net


def _check_file(path: Path, root: str, noun: str, article: str = "an") -> None:
    """A one-line WorldError unless ``path`` is a readable XML file whose root is ``root``
    (``noun``: what the file should be, for the message)."""
    if not path.is_file():
        raise WorldError(f"no such {noun}: {path}")
    tag = _root_tag(path)
    if tag != root:
        what = f"root element <{tag}>" if tag else "not readable XML"
        raise WorldError(f"not {article} {noun} ({what}): {path}")


def import_opendrive(xodr: Path, out: Path) -> Path:
    """Convert an OpenDRIVE town (e.g. CARLA's Town02.xodr) into the SUMO network ``out``."""
    xodr, out = Path(xodr), Path(out)
    _check_file(xodr, "OpenDRIVE", "OpenDRIVE file")
    out.parent.mkdir(parents=True, exist_ok=True)
    _netconvert(["--opendrive-files", str(xodr), *OPENDRIVE_OPTIONS, "--output-file", str(out)])
    return out


def export_opendrive(net: Path, out: Path) -> Path:
    """Write the SUMO network ``net`` as OpenDRIVE (``netconvert --opendrive-output``) to
    ``out``, in the network's own coordinates; netconvert's timestamp dropped, so that the same
    network gives the same bytes."""
    net, out = Path(net), Path(out)
    _check_file(net, "net", "SUMO network", "a")
    out.parent.mkdir(parents=True, exist_ok=True)
    _netconvert(["--sumo-net-file", str(net.resolve()), "--opendrive-output", str(out.resolve())])
    text = out.read_text(encoding="utf-8")
    text = re.sub(r"<!--.*?-->\s*", "", text, count=1, flags=re.S)  # the config echo
    text = re.sub(r' date="[^"]*"', "", text, count=1)
    out.write_text(text, encoding="utf-8")
    return out


def polygons_beside(net: Path) -> Path:
    """The polygon file that goes with a network file (``X.net.xml`` -> ``X.poly.xml``): the
    buildings of an imported OpenStreetMap extract."""
    net = Path(net)
    stem = net.name[: -len(".net.xml")] if net.name.endswith(".net.xml") else net.stem
    return net.with_name(f"{stem}.poly.xml")


def import_osm(osm: Path, out: Path) -> Path:
    """Convert an OpenStreetMap extract into the SUMO network ``out`` (sidewalks, crossings and
    signals from its tags, guessed where it has none), and its buildings into the polygons
    beside it (:func:`polygons_beside`), which the world reads for occlusion."""
    osm, out = Path(osm), Path(out)
    _check_file(osm, "osm", "OpenStreetMap file")
    out.parent.mkdir(parents=True, exist_ok=True)
    _netconvert(["--osm-files", str(osm), *OSM_OPTIONS, "--output-file", str(out)])
    binary = sumo_binary("polyconvert")
    home = Path(_tool_env(binary).get("SUMO_HOME", binary.resolve().parent.parent))
    typemap = home / "data" / "typemap" / "osmPolyconvert.typ.xml"
    args = ["--osm-files", str(osm), "--net-file", str(out), "--osm.keep-full-type", "false"]
    args += ["--type-file", str(typemap)] if typemap.is_file() else []
    _run_tool("polyconvert", [*args, "--output-file", str(polygons_beside(out))])
    return out


def check_net(path: Path) -> None:
    """Raise a one-line WorldError unless ``path`` is a readable SUMO network file."""
    _check_file(Path(path), "net", "SUMO network", article="a")


def main(argv: list[str] | None = None) -> int:
    """Regenerate the committed town net (or write it to --out)."""
    parser = argparse.ArgumentParser(
        prog="python -m asildrive.world.sumo.netbuild", description=main.__doc__
    )
    parser.add_argument("--out", type=Path, default=None, help="output folder (default: in place)")
    args = parser.parse_args(argv)
    try:
        print(build_town(args.out))
    except (WorldError, SumoMissingError) as exc:
        parser.exit(2, f"error: {exc}\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
