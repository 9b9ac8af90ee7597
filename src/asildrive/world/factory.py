"""The one place that names a world backend: :func:`make_world` builds a simulator,
:func:`load_map_view` reads the map of a recorded run without one.

Everything outside ``world/<backend>/`` gets its world here, so a second simulator (CARLA) is
one more entry in :data:`BACKENDS` and one more branch of :func:`load_map_view`.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from asildrive.world.base import Simulator, WorldError
from asildrive.world.cache import network_cache
from asildrive.world.mapview import MapView
from asildrive.world.route import NETWORKS, TOWN02_ENV, RouteError

BACKENDS = ("sumo", "carla")


def make_world(backend: str = "sumo", **options: Any) -> Simulator:
    """A world of ``backend``; ``options`` are the backend's own (SUMO: ``net``, a network
    file, our town when None; ``config``, a ``WorldConfig``. CARLA: ``host``, ``port``,
    ``map_name``; it connects, and a server that does not answer is one line).

    An unknown backend or a bad option value is a :class:`WorldError` (one line)."""
    check_world(backend, **options)
    if backend == "carla":
        from asildrive.world.carla.world import CarlaWorld

        carla_options = {k: v for k, v in options.items() if v is not None and k != "net"}
        return CarlaWorld(**carla_options)  # type: ignore[return-value]
    from asildrive.world.sumo.world import SumoWorld

    net = options.pop("net", None)
    return SumoWorld(Path(net) if net is not None else None, **options)


def check_world(backend: str = "sumo", **options: Any) -> None:
    """Validate what :func:`make_world` would be given, without starting anything."""
    if backend not in BACKENDS:
        raise WorldError(f"unknown world backend {backend!r} (choose from: {', '.join(BACKENDS)})")
    net = options.get("net")
    if backend == "carla":
        from asildrive.world.carla import require

        if net is not None:
            raise WorldError("--net names a SUMO network; a CARLA world loads its map by name")
        require()
        return
    if net is not None:
        from asildrive.world.sumo.netbuild import check_net

        check_net(Path(net))


def import_map(source: Path, out: Path, backend: str = "sumo") -> Path:
    """Convert a map file (an OpenDRIVE town) into ``backend``'s own network file at ``out``."""
    check_world(backend)
    from asildrive.world.sumo.netbuild import import_opendrive

    return import_opendrive(Path(source), Path(out))


def export_map(net: Path | None, out: Path, backend: str = "sumo") -> Path:
    """Write ``backend``'s network file ``net`` (our town when None) as OpenDRIVE at ``out``."""
    check_world(backend)
    from asildrive.world.sumo.netbuild import export_opendrive, town_net

    return export_opendrive(Path(net) if net is not None else town_net(), Path(out))


def network_for_xodr(xodr: Path, backend: str = "sumo") -> tuple[str | None, Path | None]:
    """The network an OpenDRIVE file is: (None, None) for our town (the file is the town's
    own export, byte for byte), else (the file, its import: converted once into
    :func:`network_cache`, by content)."""
    import tempfile

    data = Path(xodr).read_bytes()
    with tempfile.TemporaryDirectory() as tmp:
        if export_map(None, Path(tmp) / "town.xodr", backend).read_bytes() == data:
            return None, None
    digest = hashlib.sha256(data).hexdigest()[:12]
    out = network_cache() / f"{Path(xodr).stem}-{digest}.net.xml"
    if not out.is_file():
        import_map(Path(xodr), out, backend)
    return str(xodr), out


def scenario_network(network: str | None, backend: str = "sumo") -> Path | None:
    """The network file a scenario's ``network`` names, for ``make_world(net=...)``: an
    ``.xodr`` converted once (:func:`network_for_xodr`), None for none."""
    if network is None:
        return None
    if network.endswith(".xodr"):
        return network_for_xodr(Path(network), backend)[1]
    return Path(network)


def import_osm_map(source: Path, out: Path, backend: str = "sumo") -> tuple[Path, Path]:
    """Convert an OpenStreetMap extract into ``backend``'s own network file at ``out`` and its
    buildings into the polygon file beside it; (network, buildings)."""
    check_world(backend)
    from asildrive.world.sumo.netbuild import import_osm, polygons_beside

    net = import_osm(Path(source), Path(out))
    return net, polygons_beside(net)


def load_map_view(meta: Mapping[str, Any]) -> MapView:
    """The map a run's ``meta.json`` names (its ``backend``, SUMO when it names none: the
    network files; our town when it names none), read without starting a simulator."""
    backend = meta.get("backend") or "sumo"
    if backend == "sumo":
        from asildrive.world.sumo.mapbuild import map_view_for_files

        return map_view_for_files(meta.get("net_file"), meta.get("poly_file"), meta.get("add_file"))
    if backend == "carla":
        from asildrive.world.carla import require

        carla = require()
        from asildrive.world.carla.mapview import map_view_of

        xodr = Path(meta.get("xodr") or "")
        if not xodr.is_file():
            raise WorldError(f"the CARLA run's map file is gone: {xodr}")
        return map_view_of(carla.Map(meta.get("map") or "map", xodr.read_text(encoding="utf-8")))  # type: ignore[attr-defined]
    raise WorldError(f"unknown world backend {backend!r} (choose from: {', '.join(BACKENDS)})")


def generate_carla_routes(
    count: int,
    seed: int,
    map_name: str = "Town02",
    *,
    xodr: Path | None = None,
    host: str | None = None,
    port: int | None = None,
    prefix: str = "r",
) -> list[Any]:
    """``count`` seeded routes on a CARLA map: built from ``xodr`` with no server (the
    client's ``carla.Map(name, text)``), else the map of the server at ``host``:``port``."""
    from asildrive.world.carla import require

    carla: Any = require()
    from asildrive.world.carla.routegen import generate_routes as carla_routes

    if xodr is not None:
        check_xodr = Path(xodr)
        if not check_xodr.is_file():
            raise WorldError(f"no such OpenDRIVE file: {check_xodr}")
        carla_map = carla.Map(map_name, check_xodr.read_text(encoding="utf-8"))
    else:
        from asildrive.world.carla.client import DEFAULT_HOST, DEFAULT_PORT, connect

        client = connect(host or DEFAULT_HOST, port or DEFAULT_PORT)
        world = client.get_world()
        if world.get_map().name.split("/")[-1] != map_name:
            world = client.load_world(map_name)
        carla_map = world.get_map()
    return carla_routes(carla_map, count, seed, f"carla:{map_name}", prefix)


def generate_routes(
    world: Simulator, count: int, seed: int, network_name: str, prefix: str = "r"
) -> list[Any]:
    """``count`` seeded routes on ``world``'s network (``asildrive routes generate``)."""
    from asildrive.world.sumo.routegen import generate_routes as sumo_routes

    return sumo_routes(world.network, count, seed, network_name, prefix)  # type: ignore[attr-defined]


def network_file(network: str, town02: Path | None, cache: Path) -> Path | None:
    """The SUMO network a route set names: None for our town; Town02 imported (once, into
    ``cache``) from ``town02`` or ``$ASILDRIVE_TOWN02``; else the path itself."""
    if network == "town":
        return None
    if network == "town02":
        source = town02 or (Path(os.environ[TOWN02_ENV]) if os.environ.get(TOWN02_ENV) else None)
        if source is None:
            raise RouteError(
                "the town02 routes need CARLA's Town02: give --town02 FILE.xodr "
                f"or set {TOWN02_ENV} (it is never shipped)"
            )
        if not source.is_file():
            raise RouteError(f"no such Town02 file: {source}")
        digest = hashlib.sha256(source.read_bytes()).hexdigest()[:12]
        out = cache / f"town02-{digest}.net.xml"  # another Town02 file: another import
        if not out.is_file():
            cache.mkdir(parents=True, exist_ok=True)
            import_map(source, out)
        return out
    path = Path(network)
    if not path.is_file():
        raise RouteError(f"no such network file: {path} (or name one of: {', '.join(NETWORKS)})")
    return path
