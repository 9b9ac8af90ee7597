"""Small recorded runs for the report tests: one SUMO per test process, built once."""

from __future__ import annotations

import shutil
from pathlib import Path

import orjson
import pytest

from asildrive.drivers import StackDriver
from asildrive.episode import run_episode
from asildrive.evaluation.batch import Where
from asildrive.evaluation.benchmark.run import run_benchmark
from asildrive.evaluation.campaign import aggregate_summaries
from asildrive.world.route import select_routes
from asildrive.world.scenario import load_scenario
from support import SHORT_ROUTE

# (name, scenario, seed, steps): a safe-state change, and many vetoes
RUNS = (("red", "red_light_heavy_rain", 3, 120), ("veto", "random", 7, 150))
CAMPAIGN = (("random", 1, 80), ("random", 2, 80), ("heavy_rain", 2, 80))
BENCHMARK_ROUTES = SHORT_ROUTE  # two fast drivers finish it in seconds
BENCHMARK_DRIVERS = ["behavior-normal", "behavior-aggressive"]


@pytest.fixture(scope="session")
def world():
    from asildrive.world.factory import make_world

    return make_world()


@pytest.fixture(scope="session")
def recorded(world, tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """Pristine run folders by name; copy one (``run_copy``) before writing into it."""
    root = tmp_path_factory.mktemp("runs")
    for name, scenario, seed, steps in RUNS:
        sc = load_scenario(scenario, seed)
        run_episode(world, StackDriver(), None, sc, seed, out_dir=root / name, steps=steps)
    return {name: root / name for name, *_ in RUNS}


@pytest.fixture(scope="session")
def recorded_campaign(world, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A campaign folder laid out like ``asildrive run --episodes K``."""
    root = tmp_path_factory.mktemp("campaign")
    summaries = []
    for k, (scenario, seed, steps) in enumerate(CAMPAIGN):
        folder = root / f"ep{k:03d}_seed{seed}"
        sc = load_scenario(scenario, seed)
        result = run_episode(world, StackDriver(), None, sc, seed, out_dir=folder, steps=steps)
        summaries.append(result.summary)
    doc = {"aggregate": aggregate_summaries(summaries), "episodes": summaries}
    (root / "campaign.json").write_bytes(orjson.dumps(doc, option=orjson.OPT_INDENT_2))
    return root


@pytest.fixture(scope="session")
def recorded_benchmark(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A benchmark folder of ``asildrive benchmark``: two drivers, one route, one seed."""
    routes = tmp_path_factory.mktemp("routes") / "short.yaml"
    routes.write_text(BENCHMARK_ROUTES)
    root = tmp_path_factory.mktemp("benchmark")
    chosen = select_routes([str(routes)])
    run_benchmark(root, chosen, BENCHMARK_DRIVERS, 1, where=Where(workers=1), progress=False)
    return root


def copy_of(folder: Path, tmp_path: Path) -> Path:
    target = tmp_path / folder.name
    shutil.copytree(folder, target)
    return target


@pytest.fixture
def run_copy(recorded: dict[str, Path], tmp_path: Path):
    """``run_copy(name)``: a private copy of a recorded run folder."""
    return lambda name: copy_of(recorded[name], tmp_path)


@pytest.fixture
def campaign_copy(recorded_campaign: Path, tmp_path: Path) -> Path:
    return copy_of(recorded_campaign, tmp_path)


@pytest.fixture
def benchmark_copy(recorded_benchmark: Path, tmp_path: Path) -> Path:
    return copy_of(recorded_benchmark, tmp_path)
