"""Cells driven in process: deterministic by seed, the corrupt checkpoint falls back to PID."""

from __future__ import annotations

from pathlib import Path

import pytest

from asildrive.evaluation import campaign
from asildrive.evaluation.faults.suite import FaultCell, cells_for, run_cell

TIMING = ("step_wall_ms_max_in_window", "step_wall_ms_p99", "decision_latency_ms_max_in_window")
POLICIES = Path(__file__).parents[3] / "results" / "policies"


def test_cells_run_the_paced_ones_first(tmp_path: Path) -> None:
    cells = cells_for(["pedestrian_crosswalk"], ["none", "planning_hangs"], 1, tmp_path, None)
    assert [c.fault for c in cells] == ["planning_hangs", "none"]
    assert cells[0].folder == tmp_path / "cells" / "pedestrian_crosswalk" / "planning_hangs"
    assert cells[0].end - cells[0].start == 200


@pytest.mark.slow
def test_a_cell_is_deterministic_by_seed(world, tmp_path: Path) -> None:
    campaign._WORLD["world"] = world
    runs = [
        run_cell(FaultCell("lead_vehicle_emergency_brake", "both_dropout_5", 1, tmp_path / str(k)))
        for k in range(2)
    ]
    for run in runs:
        for key in TIMING:
            run.pop(key)
    assert runs[0] == runs[1]
    assert runs[0]["pass"] and runs[0]["time_to_safe_s"] == 0.0


@pytest.mark.slow
@pytest.mark.skipif(not (POLICIES / "curve" / "policy.npz").is_file(), reason="no shipped policy")
def test_a_corrupt_checkpoint_cell_drives_on_pid(world, tmp_path: Path) -> None:
    campaign._WORLD["world"] = world
    cell = run_cell(
        FaultCell("lead_vehicle_emergency_brake", "checkpoint_nan", 1, tmp_path, POLICIES)
    )
    assert cell["fallback_note"] == "fallback to PID curve: policy weights not finite"
    assert cell["guard_stops"] == 0 and cell["unmet"] == [] and cell["pass"], cell
