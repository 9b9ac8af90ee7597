"""The fuzzer's committed findings as regression scenarios: every finding file is a valid
scenario, and the ones the stack no longer fails stay fixed (driven again in-process)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from asildrive.drivers.stack import StackDriver
from asildrive.episode import run_episode
from asildrive.world.scenario import load_scenario

RESULTS = Path(__file__).parents[3] / "results" / "fuzz"
FINDINGS = sorted(RESULTS.glob("*/*/findings/*.yaml"))
# before-the-fixes findings that the fail-safe stack passes (results/fuzz/README.md); each must
# keep passing: (file under results/fuzz, the summary's count that must stay 0)
STOP, YIELD = "stop_sign_violations", "crosswalk_yield_failures"
FIXED = {
    "before/guided/findings/stop_infraction__following_in_storm__n_m2.yaml": STOP,
    "before/uniform/findings/stop_infraction__following_in_storm__n_m2.yaml": STOP,
    "before/uniform/findings/crosswalk_yield__pedestrian_crosswalk__n_w1.yaml": YIELD,
    # the camera out, the walker beside the LiDAR's corridor on the crosswalk: rule 113 waits
    "after-1/guided/findings/crosswalk_yield__pedestrian_crosswalk__none.yaml": YIELD,
}


def _seed(path: Path) -> int:
    match = re.search(r"reproduce.*--seed (\d+)", path.read_text())
    assert match, f"{path.name}: no reproduce line with --seed"
    return int(match.group(1))


def test_findings_are_committed() -> None:
    assert len(FINDINGS) >= 19
    assert all((RESULTS / name).exists() for name in FIXED)


@pytest.mark.parametrize("path", FINDINGS, ids=lambda p: f"{p.parts[-4]}/{p.parts[-3]}/{p.stem}")
def test_every_finding_is_a_scenario_with_its_seed(path: Path) -> None:
    scenario = load_scenario(str(path), _seed(path))
    assert scenario.steps > 0 and scenario.name


@pytest.mark.slow
@pytest.mark.parametrize(("name", "count"), sorted(FIXED.items()))
def test_a_fixed_finding_stays_fixed(world, name: str, count: str, tmp_path: Path) -> None:
    path = RESULTS / name
    seed = _seed(path)
    scenario = load_scenario(str(path), seed)
    result = run_episode(world, StackDriver(), None, scenario, seed, out_dir=tmp_path)
    assert result.summary[count] == 0, (name, result.summary["outcome"])
    assert result.summary["collisions"]["total"] == 0
