"""``asildrive benchmark``: every driver on the same routes, seeds and worlds, on the batch
executor; one resumable episode job per (driver, route, seed), then ``benchmark.json``.

The world of (route, seed) is seeded by the route's name and the seed only, so every driver
meets the same traffic; an episode's folder is ``episodes/<driver>/<route>_seed<k>``.
"""

from __future__ import annotations

import dataclasses
import zlib
from pathlib import Path
from typing import Any

import orjson

from asildrive.defaults import TICK_S
from asildrive.drivers.registry import make_driver
from asildrive.episode import run_episode
from asildrive.evaluation.batch import Where
from asildrive.evaluation.benchmark.aggregate import aggregate_benchmark
from asildrive.evaluation.benchmark.monitor import RouteMonitor
from asildrive.evaluation.campaign import SUMMARY_SHAPE, perception_label, run_batch
from asildrive.evaluation.executor import Worker
from asildrive.perception.factory import PerceptionOptions, check_options
from asildrive.serialization import BOOL, LIST, NUMBER, OBJECT, STR
from asildrive.world.factory import network_file
from asildrive.world.route import CARLA_PREFIX, Route, route_scenario

MIN_TIMEOUT_S = 300.0  # Leaderboard 2.0's route timeout: 300 s + advance / (10 % of the limit)
# what a finished route episode's summary.json must hold to be aggregated (resume checks it);
# not ``decisions`` (the breakdown of ticks): episodes of older runs lack it and still count
ROUTE_SUMMARY_SHAPE = {
    **SUMMARY_SHAPE,
    "scenario": STR,
    "route": {
        "completion_pct": NUMBER,
        "infractions": OBJECT,
        "collisions": [{"at_fault": BOOL}],
        "min_speed_pct": LIST,
        "min_speed_background_mps": LIST,
        "driving_score_20": NUMBER,
        "driving_score_21": NUMBER,
        "success": BOOL,
        "mean_speed_mps": NUMBER,
        "ttc_below_1_5_s": (NUMBER, None),
        "comfort": (NUMBER, None),
    },
}


@dataclasses.dataclass(frozen=True)
class RouteJob:
    """One episode of the benchmark: a driver on a route with a seed, in its own folder."""

    route: Route
    seed: int
    driver: str
    folder: Path
    net: Path | dict[str, Any] | None  # the route's network file (None: our town), or a CARLA
    # server's map (make_world's options)
    policies: Any = None
    trace: bool = False
    strategy: str = "base"
    perception: PerceptionOptions | None = None  # None: privileged
    steps: int | None = None  # None: until the route ends (a test drives its first ticks)

    summary_shape = ROUTE_SUMMARY_SHAPE  # run_batch checks a done episode's summary with it

    @property
    def key(self) -> str:
        return f"{self.folder.parent.name}/{self.folder.name}"

    @property
    def scenario(self) -> str:
        return self.route.name

    @property
    def weather(self) -> str:
        return self.route.weather

    @property
    def spec(self) -> dict[str, Any]:
        """What the route is (the manifest compares it: an edited route is another benchmark)."""
        r = self.route
        return {
            "network": r.network,
            "start": r.start,
            "turns": [t.value for t in r.turns],
            "weather": r.weather,
            "hazards": [[h.kind, h.road, dict(sorted(h.params.items()))] for h in r.hazards],
            "traffic": dataclasses.asdict(r.traffic),
        }

    @property
    def world_seed(self) -> int:
        """The traffic's seed: the route and the seed, not the driver (paired episodes)."""
        return zlib.crc32(f"{self.route.name}/{self.seed}".encode()) % 1_000_000


_WORLDS: dict[str, Any] = {}  # this worker's worlds, one per network (libsumo reloads per reset)


def _world(net: Path | dict[str, Any] | None) -> Any:
    """This worker's world for a network: a SUMO network file (None: our town), or a CARLA
    server's map (``make_world`` options, from a ``carla:<Map>`` route set)."""
    key = str(net)
    if key not in _WORLDS:
        from asildrive.world.factory import make_world

        _WORLDS[key] = make_world(**net) if isinstance(net, dict) else make_world(net=net)
    return _WORLDS[key]


def _network(
    network: str,
    town02: Path | None,
    cache: Path,
    carla: dict[str, Any],
    sensors: bool = False,
) -> Path | dict[str, Any] | None:
    """What a route set's network is to a worker: a CARLA map by name (``carla:Town02``: the
    server ``carla`` names; ``sensors``: CARLA's own camera and LiDAR for sensor mode), else
    the SUMO network file."""
    if network.startswith(CARLA_PREFIX):
        name = network[len(CARLA_PREFIX) :]
        return {"backend": "carla", "map_name": name, "sensors": sensors, **carla}
    return network_file(network, town02, cache)


def drive_route(job: RouteJob) -> dict[str, Any]:
    """Run one route episode in this process; its summary (with the ``route`` record)."""
    world = _world(job.net)
    plan = world.plan_route(job.route)
    longest_s = MIN_TIMEOUT_S + plan.length_m / (0.1 * plan.speed_limit_mps)
    scenario = route_scenario(job.route, plan, int(longest_s / TICK_S) + 1)
    driver = make_driver(job.driver, policies=job.policies)
    result = run_episode(
        world,
        driver,
        job.perception,
        scenario,
        job.world_seed,
        out_dir=job.folder,
        steps=job.steps,
        trace=job.trace,
        monitor=RouteMonitor(plan),
        decisions=True,
    )
    summary = result.summary
    summary.update(driver=job.driver, route_seed=job.seed, split=job.route.split)
    (job.folder / "summary.json").write_bytes(orjson.dumps(summary, option=orjson.OPT_INDENT_2))
    return summary


def run_benchmark(
    out: Path,
    routes: list[Route],
    drivers: list[str],
    seeds: int,
    *,
    where: Where,
    town02: Path | None = None,
    policies: Path | None = None,
    trace: bool = False,
    progress: bool = True,
    carla: dict[str, Any] | None = None,
    perception: PerceptionOptions | None = None,
) -> dict[str, Any]:
    """Check everything (drivers, networks, every route on its network), then drive the
    batch; ``benchmark.json`` in ``out``. ``carla``: the server (``host``, ``port``) that the
    ``carla:<Map>`` route sets run on; ``perception``: every driver's (privileged unless
    told: a sensor-mode run is another benchmark, its folder's manifest says which)."""
    if perception is not None:
        check_options(perception)
    for name in drivers:
        make_driver(name, policies=policies)
    out.mkdir(parents=True, exist_ok=True)
    server = {k: v for k, v in (carla or {}).items() if v is not None}
    sensors = perception is not None and perception.mode == "sensor"
    nets = {
        r.network: _network(r.network, town02, out / "networks", server, sensors) for r in routes
    }
    lengths = {}
    for r in routes:
        lengths[r.name] = _world(nets[r.network]).plan_route(r).length_m
    batch = [
        RouteJob(
            r,
            k,
            d,
            out / "episodes" / d / f"{r.name}_seed{k}",
            nets[r.network],
            policies,
            trace,
            perception=perception,
        )
        for d in drivers
        for r in routes
        for k in range(seeds)
    ]
    worker = Worker(drive_route)
    summaries = run_batch(out, batch, None, where, progress, worker)
    for job, s in zip(batch, summaries, strict=True):
        s.setdefault("driver", job.driver)
        s.setdefault("route_seed", job.seed)
        s.setdefault("split", job.route.split)
    doc = aggregate_benchmark(summaries, drivers, routes, lengths, seeds)
    doc["perception"] = perception_label(perception)
    doc["worst"] = _worst_again(out, batch, summaries, where, progress)
    (out / "benchmark.json").write_bytes(orjson.dumps(doc, option=orjson.OPT_INDENT_2))
    return doc


def _worst_again(
    out: Path, batch: list[RouteJob], summaries: list[dict[str, Any]], where: Where, progress: bool
) -> dict[str, str]:
    """Each driver's worst episode (lowest driving score, then key) driven again with its
    trace into ``worst/<driver>/`` (the same seed replays it exactly), for the report."""
    worst: dict[str, tuple[float, str, RouteJob]] = {}
    for job, s in zip(batch, summaries, strict=True):
        if s["outcome"] == "error":
            continue
        entry = (s["driving_score"], job.key, job)
        if job.driver not in worst or entry[:2] < worst[job.driver][:2]:
            worst[job.driver] = entry
    again = [
        dataclasses.replace(job, folder=out / "worst" / job.driver / job.folder.name, trace=True)
        for _, _, job in worst.values()
    ]
    if again:
        run_batch(out / "worst", again, None, where, progress, Worker(drive_route))
    return {job.driver: str(job.folder.relative_to(out)) for job in again}
