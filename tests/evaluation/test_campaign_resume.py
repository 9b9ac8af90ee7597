"""Resuming a campaign folder whose files are damaged (issue 15, "Fail safe"): one line naming
the file and exit code 2 before anything is driven, nothing in the folder changed; an episode
moved away is driven again, the others are kept."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from asildrive.cli import app

RUNNER = CliRunner()
ARGS = ("run", "--scenario", "random", "--seed", "5", "--steps", "20", "--episodes", "2")


def _run(folder: Path):
    result = RUNNER.invoke(app, [*ARGS, "--jobs", "1", "--out", str(folder)])
    assert "Traceback" not in result.output
    return result


@pytest.fixture(scope="module")
def pristine(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("campaign") / "c"
    result = _run(folder)
    assert result.exit_code == 0, result.output
    return folder


@pytest.fixture
def campaign(pristine: Path, tmp_path: Path) -> Path:
    return Path(shutil.copytree(pristine, tmp_path / "c"))


def _state(folder: Path) -> dict[str, tuple[bytes, int]]:
    return {
        str(p.relative_to(folder)): (p.read_bytes(), p.stat().st_mtime_ns)
        for p in sorted(folder.rglob("*"))
        if p.is_file()
    }


def _refused(folder: Path) -> str:
    before = _state(folder)
    result = _run(folder)
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), result.output
    assert _state(folder) == before  # nothing rewritten, nothing removed
    return lines[0]


def test_a_cut_summary_is_refused_and_nothing_changes(campaign: Path) -> None:
    path = campaign / "ep001_seed6" / "summary.json"
    data = path.read_bytes()[:200]
    path.write_bytes(data)
    line = data.count(b"\n") + 1
    assert _refused(campaign) == (
        f"error: {path}:{line}: not an episode summary: cut short (the JSON ends "
        f"unfinished) (nothing was changed; move {path.parent} away to drive that episode again)"
    )


@pytest.mark.parametrize(
    ("data", "why"),
    [
        (b"", "empty file, not an episode summary"),
        (b"[]", "not an episode summary (a list, expected an object)"),
        (b'{"outcome": "timeout"}', "not an episode summary (no 'weather')"),
        (bytes(range(200, 256)), "not an episode summary: not UTF-8 text (byte 0)"),
    ],
)
def test_a_damaged_summary_is_refused(campaign: Path, data: bytes, why: str) -> None:
    path = campaign / "ep000_seed5" / "summary.json"
    path.write_bytes(data)
    line = _refused(campaign)
    assert line.startswith(f"error: {path}") and why in line


@pytest.mark.parametrize(
    ("data", "why"),
    [
        (b'{"net": null, "episodes": [', ":1: not a batch manifest: cut short"),
        (b"", ": empty file, not a batch manifest"),
        (b'{"net": null}', ": not a batch manifest (no 'episodes')"),
    ],
)
def test_a_damaged_manifest_is_refused(campaign: Path, data: bytes, why: str) -> None:
    path = campaign / "jobs.json"
    path.write_bytes(data)
    line = _refused(campaign)
    assert line.startswith(f"error: {path}{why}")
    tail = "nothing was changed; give another --out)"
    assert line.endswith(f"(it says what {campaign} holds: {tail}")


def test_an_episode_moved_away_is_driven_again_and_the_others_kept(
    campaign: Path, tmp_path: Path
) -> None:
    kept = _state(campaign / "ep000_seed5")
    shutil.move(campaign / "ep001_seed6", tmp_path / "damaged")
    result = _run(campaign)
    assert result.exit_code == 0, result.output
    assert _state(campaign / "ep000_seed5") == kept
    again = json.loads((campaign / "ep001_seed6" / "summary.json").read_text())
    moved = json.loads((tmp_path / "damaged" / "summary.json").read_text())
    assert again["seed"] == moved["seed"] == 6 and again["distance_m"] == moved["distance_m"]


def test_a_route_episode_needs_its_route_record(campaign: Path) -> None:
    from asildrive.evaluation.benchmark.run import ROUTE_SUMMARY_SHAPE, RouteJob
    from asildrive.evaluation.campaign import SUMMARY_SHAPE, _done
    from asildrive.serialization import DataError

    assert RouteJob.summary_shape is ROUTE_SUMMARY_SHAPE
    folder = campaign / "ep000_seed5"  # a campaign episode: no route record
    assert _done(folder, SUMMARY_SHAPE)["seed"] == 5
    with pytest.raises(DataError, match=r"summary\.json: not an episode summary \(no 'route'\)"):
        _done(folder, ROUTE_SUMMARY_SHAPE)
    assert _done(campaign / "nope", ROUTE_SUMMARY_SHAPE) is None
