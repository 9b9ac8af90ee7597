"""Replay frames from a known trace: pixel checks on what is drawn where."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from asildrive.cli import app
from asildrive.drivers import StackDriver
from asildrive.episode import run_episode
from asildrive.replay.animate import animation_bytes, frame_indices
from asildrive.replay.render import EGO, LIGHT, FrameRenderer, panel_lines
from asildrive.replay.run import ReplayError, load_run
from asildrive.world.scenario import load_scenario


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    from asildrive.world.factory import make_world

    folder = tmp_path_factory.mktemp("red")
    scenario = load_scenario("red_light_heavy_rain", 1)
    run_episode(make_world(), StackDriver(), None, scenario, 1, out_dir=folder, steps=220)
    return load_run(folder)


def _red_stop(run) -> int:
    return next(
        i
        for i, t in enumerate(run.ticks)
        if t["perception"]["traffic_light"]["state"] == "red"
        and t["perception"]["ego_speed_kmh"] < 0.5
    )


def test_the_ego_is_at_the_centre(run) -> None:
    renderer = FrameRenderer(run, 800)
    frame = renderer.render(_red_stop(run))
    assert frame.shape == (800, 800, 3) and frame.dtype == np.uint8
    centre = frame[396:405, 396:405].reshape(-1, 3).astype(int)
    tinted = np.array(EGO) * 0.7 + 150 * 0.3  # heavy rain greys the view
    assert np.min(np.abs(centre - tinted).sum(axis=1)) < 40


def test_a_red_light_is_drawn_red(run) -> None:
    index = _red_stop(run)
    tick = run.ticks[index]
    renderer = FrameRenderer(run, 800)
    frame = renderer.render(index)
    red = [li for li in tick["lights"] if li["state"] == "red"]
    assert red
    corner = renderer._crop(tick["ego"]["x"], tick["ego"]["y"])[1]
    x, y = renderer._px(np.array([[red[0]["x"], red[0]["y"]]]), corner)[0] // 4
    b, g, r = frame[int(y), int(x)].astype(int)
    assert (b, g, r) == LIGHT["r"] == LIGHT["red"]


def test_old_runs_spell_light_states_as_letters() -> None:
    assert [LIGHT[k] for k in "ryg"] == [LIGHT[k] for k in ("red", "yellow", "green")]


def test_the_panel_explains_the_decision(run) -> None:
    text = " | ".join(t for t, _ in panel_lines(run.ticks[_red_stop(run)]))
    assert "STOP" in text and "safe state" in text and "rule" in text and "HardRainNoon" in text


def test_frame_ranges_and_animation(run) -> None:
    assert list(frame_indices(run, 1.0, 2.0, 5)) == [20, 25, 30, 35, 40]
    with pytest.raises(ReplayError, match="no ticks between"):
        frame_indices(run, 100.0, 200.0, 1)
    gif = animation_bytes(run, "gif", every=20, size=200)
    assert gif[:6] in (b"GIF89a", b"GIF87a")


def test_cli_replay_writes_frames_and_animations(run, tmp_path: Path) -> None:
    runner = CliRunner()
    png = tmp_path / "f.png"
    result = runner.invoke(app, ["replay", str(run.folder), "--frame", "10", "--out", str(png)])
    assert result.exit_code == 0, result.output
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    mp4 = tmp_path / "a.mp4"
    result = runner.invoke(
        app,
        ["replay", str(run.folder), "--out", str(mp4), "--from", "1", "--to", "3", "--size", "200"],
    )
    assert result.exit_code == 0, result.output
    assert mp4.stat().st_size > 1000 and b"ftyp" in mp4.read_bytes()[:64]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("replay", "/nonexistent/run", "--frame", "1", "--out", "f.png"), "no such run folder"),
        (("replay", "{run}", "--frame", "99999", "--out", "f.png"), "tick 99999 is not in"),
        (("replay", "{run}", "--out", "x.avi"), "unsupported animation format '.avi'"),
    ],
)
def test_replay_user_mistakes(run, tmp_path: Path, args: tuple, message: str) -> None:
    args = tuple(a.replace("{run}", str(run.folder)) for a in args)
    result = CliRunner().invoke(app, list(args))
    assert result.exit_code == 2 and message in result.output, result.output
    assert "Traceback" not in result.output


def test_a_corrupt_trace_is_a_one_line_error(run, tmp_path: Path) -> None:
    first = (run.folder / "trace.jsonl").read_text().splitlines()[0]
    (tmp_path / "trace.jsonl").write_text(f"{first}\nnot json\n")
    with pytest.raises(ReplayError, match=r"trace\.jsonl:2: not a trace line"):
        load_run(tmp_path)
