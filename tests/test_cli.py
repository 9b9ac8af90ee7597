"""The CLI in-process: user mistakes get one line and a non-zero exit, never a traceback."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from asildrive.cli import app

RUNNER = CliRunner()

GOOD_RULE = """\
rules:
  - id: 7
    category: weather
    condition: "precipitation >= 60"
    action: {type: speed_factor, factor: 0.5}
    severity: high
    rationale: Slow down in heavy rain.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires: [{precipitation: 80}]
      quiet: [{precipitation: 10}]
"""


def _run(*args: str):
    result = RUNNER.invoke(app, list(args))
    assert "Traceback" not in result.output
    return result


def test_rules_check_passes_on_the_shipped_base() -> None:
    result = _run("rules", "check")
    assert result.exit_code == 0, result.output
    assert "rules OK" in result.output


def test_rules_check_reports_file_line(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(GOOD_RULE.replace("precipitation >= 60", "rain >= 60"))
    result = _run("rules", "check", str(bad))
    assert result.exit_code == 1
    assert f"{bad}:4: rule 7: condition column 1: unknown field 'rain'" in result.output


def test_rules_check_rejects_code_without_running_it(tmp_path: Path) -> None:
    marker = tmp_path / "pwned"
    evil = tmp_path / "evil.yaml"
    evil.write_text(
        GOOD_RULE.replace('"precipitation >= 60"', f"\"__import__('os').system('touch {marker}')\"")
    )
    result = _run("rules", "check", str(evil))
    assert result.exit_code == 1 and "evil.yaml:4" in result.output
    assert not marker.exists()


@pytest.mark.parametrize(
    ("text", "line"),
    [('rules: [\n  - id: 1\n    condition: "speed >"\n', 2), ("not: [valid\n", 2)],
)
def test_rules_check_malformed_yaml(tmp_path: Path, text: str, line: int) -> None:
    path = tmp_path / "broken.yaml"
    path.write_text(text)
    result = _run("rules", "check", str(path))
    assert result.exit_code == 1
    assert f"{path}:{line}: malformed YAML" in result.output


def test_rules_check_missing_file(tmp_path: Path) -> None:
    result = _run("rules", "check", str(tmp_path / "missing.yaml"))
    assert result.exit_code == 2 and "no such rules file" in result.output


def test_rules_list_json(tmp_path: Path) -> None:
    path = tmp_path / "one.yaml"
    path.write_text(GOOD_RULE)
    result = _run("rules", "list", str(path), "--json")
    assert result.exit_code == 0
    rows = json.loads(result.output)
    assert rows[0]["id"] == 7 and rows[0]["action"] == {"type": "speed_factor", "factor": 0.5}


def test_rules_list_table_of_the_base() -> None:
    result = _run("rules", "list")
    assert result.exit_code == 0 and "53" in result.output


def test_bench_decision_json() -> None:
    result = _run("bench", "decision", "--states", "300", "--json")
    assert result.exit_code == 0, result.output
    figures = json.loads(result.output)
    assert {"p50_ms", "p99_ms", "max_ms"} <= figures.keys()
    assert 0 < figures["p50_ms"] <= figures["p99_ms"] <= figures["max_ms"]


def test_decide_example_explains() -> None:
    result = _run("decide", "--example", "red_light_heavy_rain")
    assert result.exit_code == 0, result.output
    assert "STOP" in result.output and "safety" in result.output


def test_decide_json_from_a_file(tmp_path: Path) -> None:
    path = tmp_path / "state.yaml"
    path.write_text("ego_speed_kmh: 20\nenvironment: {precipitation: 90, wetness: 90}\n")
    result = _run("decide", str(path), "--json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    assert data["decision"]["target_speed_kmh"] < 20.0
    assert 0.0 <= data["command"]["throttle"] <= 1.0


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("decide", "--example", "nope"), "unknown example 'nope' (choose from:"),
        (("decide",), "give a STATE_FILE or --example NAME"),
        (
            ("decide", "--example", "heavy_rain", "--strategy", "warp"),
            "unknown strategy 'warp' (choose from: base, curve, speed, hybrid)",
        ),
    ],
)
def test_decide_user_mistakes(args: tuple[str, ...], message: str) -> None:
    result = _run(*args)
    assert result.exit_code == 2 and message in result.output


def test_decide_bad_state_file(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text("traffic_light: {state: purple}\n")
    result = _run("decide", str(path))
    assert result.exit_code == 2 and "choose from: none, red" in result.output
    path.write_text("not: [valid\n")
    result = _run("decide", str(path))
    assert result.exit_code == 2 and "malformed YAML" in result.output


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (f"ego_speed_kmh: {'9' * 400}\n", "s.yaml[0].ego_speed_kmh: number too large (400 digits)"),
        ("[]\n", "s.yaml: no perception state in the file"),
        ("", "s.yaml: no perception state in the file"),
        (b"ego_speed_kmh: 3\n\xff\xfe\n", "s.yaml: not a text file (byte 17 is not UTF-8)"),
    ],
)
def test_decide_damaged_state_files(tmp_path: Path, text: str | bytes, message: str) -> None:
    path = tmp_path / "s.yaml"
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    result = _run("decide", str(path))
    assert result.exit_code == 2 and message in result.output
    assert len(result.output.strip().splitlines()) == 1


@pytest.mark.parametrize("command", [("decide",), ("run", "--out", "o", "--scenario")])
def test_a_binary_file_is_named_not_a_traceback(command: tuple[str, ...], tmp_path: Path) -> None:
    path = tmp_path / "garbage.yaml"
    path.write_bytes(bytes(range(128, 256)) * 2)
    result = _run(*command, str(path))
    assert result.exit_code == 2, result.output
    assert path.name in result.output and "utf-8" in result.output.lower()


# --- the world commands (SUMO in-process, one simulation per worker) ---------------------------


def test_scenarios_lists_the_templates() -> None:
    result = _run("scenarios")
    assert result.exit_code == 0
    for name in ("random", "heavy_rain", "pedestrian_crosswalk", "sensor_dropout"):
        assert name in result.output


def test_run_writes_trace_and_summary(tmp_path: Path) -> None:
    result = _run(
        "run",
        "--scenario",
        "heavy_rain",
        "--seed",
        "2",
        "--steps",
        "60",
        "--out",
        str(tmp_path),
        "--json",
    )
    assert result.exit_code == 0, result.output
    summary = json.loads(result.output)
    for key in (
        "outcome",
        "collisions",
        "red_light_violations",
        "crosswalk_yield_failures",
        "rule_triggers",
        "safe_states",
        "driving_score",
        "hazard",
    ):
        assert key in summary
    assert summary["steps"] == 60 and summary["collisions"]["total"] == 0
    lines = (tmp_path / "trace.jsonl").read_text().splitlines()
    assert len(lines) == 60
    tick = json.loads(lines[-1])
    assert {"perception", "decision", "command", "ego", "actors", "lights", "path"} <= set(tick)
    assert len(tick["decision"]["recommendations"]) == 4


def test_run_campaign_and_rule_coverage(tmp_path: Path) -> None:
    result = _run(
        "run",
        "--scenario",
        "random",
        "--seed",
        "3",
        "--episodes",
        "2",
        "--steps",
        "40",
        "--out",
        str(tmp_path / "camp"),
    )
    assert result.exit_code == 0, result.output
    assert (tmp_path / "camp" / "campaign.json").exists()
    assert len(list((tmp_path / "camp").glob("ep*/summary.json"))) == 2
    result = _run("rules", "coverage", str(tmp_path / "camp"), "--json")
    assert result.exit_code == 0, result.output
    report = json.loads(result.output)
    assert report["episodes"] == 2 and report["rules"] >= 100
    assert all("reason" in r for r in report["per_rule"] if r["count"] == 0)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("run", "--scenario", "nope"), "unknown scenario 'nope' (choose from: random"),
        (("run", "--weather", "Foggy"), "unknown --weather preset 'Foggy' (choose from: Clear"),
        (
            ("run", "--strategy", "warp"),
            "unknown strategy 'warp' (choose from: base, curve, speed, hybrid)",
        ),
        (("run", "--net", "/nonexistent/x.net.xml"), "no such SUMO network"),
        (("rules", "coverage", "/nonexistent/run"), "no such run folder"),
        (
            ("world", "import", "--opendrive", "/nonexistent/t.xodr", "--out", "/tmp/x.net.xml"),
            "no such OpenDRIVE file",
        ),
    ],
)
def test_world_user_mistakes(tmp_path: Path, args: tuple[str, ...], message: str) -> None:
    extra = ("--out", str(tmp_path / "o")) if args[0] == "run" else ()
    result = _run(*args, *extra)
    assert result.exit_code == 2 and message in result.output, result.output


def test_run_bad_scenario_file(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text("name: x\nhazard: {kind: meteor}\n")
    result = _run("run", "--scenario", str(path), "--out", str(tmp_path / "o"))
    assert result.exit_code == 2 and "unknown hazard 'meteor' (choose from: none" in result.output


def test_drivers_lists_the_registry() -> None:
    result = _run("drivers")
    assert result.exit_code == 0 and "stack_no_rules" in result.output


def test_run_with_an_unknown_driver_names_the_choices(tmp_path: Path) -> None:
    result = _run("run", "--driver", "nope", "--out", str(tmp_path / "o"))
    assert result.exit_code == 2
    assert "unknown driver 'nope' (choose from: stack, stack_no_rules, stack-" in result.output
    assert not (tmp_path / "o").exists()  # nothing started, nothing written


def test_run_the_rules_ablation_driver(tmp_path: Path) -> None:
    folder = tmp_path / "ablation"
    result = _run("run", "--driver", "stack_no_rules", "--steps", "40", "--out", str(folder))
    assert result.exit_code == 0, result.output
    meta = json.loads((folder / "meta.json").read_text())
    assert meta["driver"] == "stack_no_rules" and meta["driver_config"]["rules"] is False
    trace = [json.loads(line) for line in (folder / "trace.jsonl").read_text().splitlines()]
    assert all(t["decision"]["triggered_rules"] == [] for t in trace)


def test_train_with_an_unknown_observation_names_the_choices(tmp_path: Path) -> None:
    args = ("train", "--controller", "curve", "--observation", "full", "--out", str(tmp_path))
    result = _run(*args)
    assert result.exit_code == 2
    assert "unknown observation 'full' (choose from: paper, ours)" in result.output
    assert not any(tmp_path.iterdir())  # nothing written


def test_train_with_an_unknown_acts_names_the_choices(tmp_path: Path) -> None:
    result = _run("train", "--controller", "curve", "--acts", "sometimes", "--out", str(tmp_path))
    assert result.exit_code == 2
    assert "unknown --acts 'sometimes' (choose from: curves, everywhere)" in result.output


def test_record_sensors_needs_sensor_mode(tmp_path: Path) -> None:
    result = _run(
        "run", "--scenario", "random", "--seed", "1", "--record-sensors", "--out", str(tmp_path)
    )
    assert result.exit_code == 2 and "it needs --perception sensor" in result.output


@pytest.mark.parametrize("command", ["run", "benchmark"])
def test_another_detector_needs_sensor_mode(command: str, tmp_path: Path) -> None:
    where = ["--routes", "town:test"] if command == "benchmark" else ["--scenario", "random"]
    result = _run(command, *where, "--detector", "yolo", "--out", str(tmp_path))
    assert result.exit_code == 2
    assert "--detector yolo detects in camera frames: it needs --perception sensor" in result.output
