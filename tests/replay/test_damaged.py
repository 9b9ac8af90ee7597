"""Damaged run folders (issue 15, "Fail safe"): a cut trace replays the ticks it has and says
where it ends; any other damage is one line ``error: <file>:<line>: <what>`` and exit code 2;
the damaged file is never changed."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from asildrive.cli import app
from asildrive.drivers import StackDriver
from asildrive.episode import run_episode
from asildrive.replay.animate import frame_indices
from asildrive.replay.run import ReplayError, load_run
from asildrive.replay.trace import TraceError, read_trace
from asildrive.world.scenario import load_scenario

STEPS = 40
RUNNER = CliRunner()


@pytest.fixture(scope="module")
def pristine(world, tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("pristine") / "run"
    scenario = load_scenario("random", 3)
    run_episode(world, StackDriver(), None, scenario, 3, out_dir=folder, steps=STEPS)
    return folder


@pytest.fixture
def run_dir(pristine: Path, tmp_path: Path) -> Path:
    return Path(shutil.copytree(pristine, tmp_path / "run"))


def _lines(path: Path) -> list[bytes]:
    return path.read_bytes().splitlines(keepends=True)


def _cut_last_line(trace: Path) -> None:
    lines = _lines(trace)
    trace.write_bytes(b"".join(lines[:-1]) + lines[-1][: len(lines[-1]) // 2])


def _cli(*args: str):
    result = RUNNER.invoke(app, [str(a) for a in args])
    assert "Traceback" not in result.output
    return result


def _one_error_line(result) -> str:
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), result.output
    return lines[0]


# --- a cut trace: the ticks it has, and where it ends -----------------------------------------


def test_a_complete_trace_is_not_truncated(run_dir: Path) -> None:
    trace = read_trace(run_dir / "trace.jsonl")
    assert [t["tick"] for t in trace.ticks] == list(range(STEPS))
    assert trace.truncated is None
    assert load_run(run_dir).notices == []


def test_a_cut_last_line_loads_the_complete_ticks(run_dir: Path) -> None:
    path = run_dir / "trace.jsonl"
    _cut_last_line(path)
    before = path.read_bytes()
    trace = read_trace(path)
    assert len(trace.ticks) == STEPS - 1
    assert (trace.truncated.line, trace.truncated.last_tick) == (STEPS, STEPS - 2)
    expected = f"{path}:{STEPS}: truncated after tick {STEPS - 2} (the run did not finish)"
    assert str(trace.truncated) == expected
    run = load_run(run_dir)
    assert run.notices == [expected] and len(run.ticks) == STEPS - 1
    assert path.read_bytes() == before


def test_a_trace_cut_in_half_keeps_the_first_half(run_dir: Path) -> None:
    path = run_dir / "trace.jsonl"
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    trace = read_trace(path)
    assert trace.truncated is not None
    assert len(trace.ticks) == trace.truncated.last_tick + 1 == trace.truncated.line - 1


def test_no_summary_means_the_run_did_not_finish(run_dir: Path) -> None:
    (run_dir / "summary.json").unlink()
    notices = load_run(run_dir).notices
    assert notices == [
        f"{run_dir / 'summary.json'}: missing (the run did not finish; the trace ends after "
        f"tick {STEPS - 1})"
    ]


def test_replay_of_a_cut_trace_draws_the_ticks_there_and_warns(run_dir: Path) -> None:
    trace = run_dir / "trace.jsonl"
    _cut_last_line(trace)
    (run_dir / "summary.json").unlink()  # as a killed run leaves it
    before = trace.read_bytes()
    last = STEPS - 2
    result = _cli("replay", run_dir, "--frame", last, "--out", run_dir / "f.png")
    assert result.exit_code == 0, result.output
    warning = f"warning: {trace}:{STEPS}: truncated after tick {last} (the run did not finish)"
    assert warning in result.output.splitlines()
    assert (run_dir / "f.png").stat().st_size > 0
    assert len(frame_indices(load_run(run_dir), None, None, 1)) == STEPS - 1
    beyond = _cli("replay", run_dir, "--frame", last + 1, "--out", run_dir / "g.png")
    assert beyond.exit_code == 2
    assert beyond.output.strip().splitlines() == [
        warning,
        f"error: tick {last + 1} is not in {run_dir} (ticks 0..{last}; the trace is cut there, "
        "the run did not finish)",
    ]
    gif = _cli("replay", run_dir, "--every", "8", "--size", "200", "--out", run_dir / "a.gif")
    assert gif.exit_code == 0 and warning in gif.output
    assert trace.read_bytes() == before


def test_report_of_a_cut_trace_shows_a_notice(run_dir: Path) -> None:
    trace = run_dir / "trace.jsonl"
    _cut_last_line(trace)
    result = _cli("report", run_dir)
    assert result.exit_code == 0, result.output
    assert f"warning: {trace}:{STEPS}: truncated after tick {STEPS - 2}" in result.output
    page = (run_dir / "report.html").read_text()
    assert "unfinished run:" in page and f"truncated after tick {STEPS - 2}" in page


# --- any other damage: one line naming the file and the line ----------------------------------


def _tick(run_dir: Path, n: int) -> dict:
    return json.loads(_lines(run_dir / "trace.jsonl")[n])


def _replace_line(run_dir: Path, n: int, line: bytes) -> None:
    path = run_dir / "trace.jsonl"
    lines = _lines(path)
    lines[n] = line + b"\n"
    path.write_bytes(b"".join(lines))


def _edited(run_dir: Path, n: int, edit) -> bytes:
    tick = _tick(run_dir, n)
    edit(tick)
    return json.dumps(tick).encode()


MIDDLE = [
    (lambda d: b"this is not json", "not a trace line: not valid JSON ("),
    (lambda d: b"[1, 2]", "not a trace line: a list, expected an object"),
    (lambda d: b"\xff\xfe garbage", "not a trace line: not UTF-8 text (byte 0)"),
    (lambda d: b"", "not a trace line: empty line"),
    (
        lambda d: _edited(d, 10, lambda t: t.update(tick="ten")),
        "not a trace line: 'tick' is \"ten\", expected an integer",
    ),
    (lambda d: _edited(d, 10, lambda t: t.pop("ego")), "not a trace line: no 'ego'"),
    (
        lambda d: _edited(d, 10, lambda t: t["decision"].update(stop=1)),
        "not a trace line: 'decision.stop' is 1, expected a boolean",
    ),
    (
        lambda d: _edited(d, 10, lambda t: t["actors"].append({"x": 1})),
        "not a trace line: no 'actors[",
    ),
    (lambda d: json.dumps(_tick(d, 9)).encode(), "tick 9 where tick 10 was due"),
    (
        lambda d: _edited(d, 10, lambda t: t.update(v=2)),
        "trace schema v2 (this asildrive reads v1)",
    ),
]


@pytest.mark.parametrize(("line", "message"), MIDDLE)
def test_a_damaged_line_in_the_middle_is_an_error(run_dir: Path, line, message: str) -> None:
    trace = run_dir / "trace.jsonl"
    _replace_line(run_dir, 10, line(run_dir))
    before = trace.read_bytes()
    with pytest.raises(TraceError) as exc:
        load_run(run_dir)
    text = str(exc.value)
    assert text.startswith(f"{trace}:11: ") and message in text and "\n" not in text
    for command in (
        ("replay", run_dir, "--frame", "2", "--out", run_dir / "f.png"),
        ("report", run_dir),
    ):
        assert _one_error_line(_cli(*command)) == f"error: {text}"
    assert trace.read_bytes() == before
    assert not (run_dir / "f.png").exists() and not (run_dir / "report.html").exists()


@pytest.mark.parametrize(
    ("data", "message"),
    [
        (b"", "trace.jsonl: empty (no tick was recorded)"),
        (b"\n\n", "trace.jsonl: empty (no tick was recorded)"),
        (bytes(range(128, 256)), "trace.jsonl:1: not a trace line: not UTF-8 text (byte 0)"),
        (b'{"v": 1, "tick": 0, "t"', "trace.jsonl:1: not a trace line: cut short"),
    ],
)
def test_a_trace_without_a_complete_tick_is_an_error(
    run_dir: Path, data: bytes, message: str
) -> None:
    (run_dir / "trace.jsonl").write_bytes(data)
    line = _one_error_line(_cli("replay", run_dir, "--frame", "0", "--out", run_dir / "f.png"))
    assert line.startswith(f"error: {run_dir}/") and message in line


DOCUMENTS = [
    (lambda b: b[: len(b) // 2], ":{line}: not {what}: cut short (the JSON ends unfinished)"),
    (lambda b: b"", ": empty file, not {what}"),
    (lambda b: bytes(range(128, 256)), ":1: not {what}: not UTF-8 text (byte 0)"),
    (lambda b: b"[1, 2]", ": not {what} (a list, expected an object)"),
    (lambda b: b'{\n  "a": 1,,\n}', ":2: not {what}: not valid JSON ("),
]


@pytest.mark.parametrize(
    ("name", "what"), [("summary.json", "an episode summary"), ("meta.json", "a run's meta file")]
)
@pytest.mark.parametrize(("damage", "message"), DOCUMENTS)
def test_a_damaged_summary_or_meta_is_one_line(
    run_dir: Path, name: str, what: str, damage, message: str
) -> None:
    path = run_dir / name
    original = path.read_bytes()
    path.write_bytes(damage(original))
    line = original[: len(original) // 2].count(b"\n") + 1
    expected = f"error: {path}" + message.format(line=line, what=what)
    with pytest.raises(ReplayError):
        load_run(run_dir)
    for command in (
        ("replay", run_dir, "--frame", "2", "--out", run_dir / "f.png"),
        ("report", run_dir),
    ):
        assert _one_error_line(_cli(*command)).startswith(expected)
    assert path.read_bytes() == damage(original)
