"""rules generate / accept: the mapper keeps executable candidates and says why it drops others."""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import Any

import pytest
import yaml
from typer.testing import CliRunner

from asildrive.cli import app
from asildrive.knowledge.actions import ACTIONS
from asildrive.knowledge.fields import FIELDS
from asildrive.knowledge.rules import check_rule_files, default_rule_files, load_rules
from asildrive.refinement.providers.replay import ReplayProvider
from asildrive.refinement.rulegen import generate, map_candidates, rules_prompt

RUNNER = CliRunner()


@pytest.fixture
def base_copy(tmp_path: Path) -> Path:
    folder = tmp_path / "rules"
    folder.mkdir()
    for path in default_rule_files():
        shutil.copy(path, folder / path.name)
    return folder


def _candidates(tmp_path: Path) -> Path:
    out = tmp_path / "candidates.yaml"
    result = RUNNER.invoke(app, ["rules", "generate", "--provider", "replay", "--out", str(out)])
    assert result.exit_code == 0, result.output
    return out


def test_replay_generation_keeps_executable_drops_the_rest(tmp_path: Path) -> None:
    mapped, info = generate(ReplayProvider(), default_rule_files())
    kept = {r["name"] for r in mapped.kept}
    assert kept == {
        "night_fog_slow_down",
        "cyclist_wet_road_pass_wide",
        "closing_in_rain_increase_gap",
        "sun_glare_light_ahead_slow",
    }
    reasons = {d.name: d.reason for d in mapped.dropped}
    assert reasons["horn_warn_pedestrian_near_road"].startswith("unsupported action 'horn'")
    assert "flash_headlights" in reasons["flash_headlights_oncoming_at_night"]
    assert reasons["school_zone_speed_cap"].startswith("unobservable condition")
    assert "pedestrian_eye_contact" in reasons["yield_without_pedestrian_eye_contact"]
    assert reasons["red_light_slow_approach"].startswith("malformed condition")
    assert reasons["heavy_rain_half_speed"] == "same condition and action as rule 53"
    assert info["model"] == "claude-sonnet (recorded)"
    used = {r.id for r in load_rules()}
    assert not used & {r["id"] for r in mapped.kept}
    assert all(r["provenance"]["reviewed"] == "pending" for r in mapped.kept)


def test_the_mapper_reads_the_registries() -> None:
    prompt = rules_prompt(load_rules(), "weather", 5).user
    assert all(f"- {name} (" in prompt for name in FIELDS)
    assert all(f"- {kind}:" in prompt for kind in ACTIONS)
    rule: dict[str, Any] = {
        "name": "x",
        "category": "weather",
        "condition": "precipitation >= 95",
        "action": {"type": "speed_cap", "kmh": 10},
        "severity": "high",
        "rationale": "Downpour.",
        "examples": {"fires": [{"precipitation": 99}], "quiet": [{"precipitation": 10}]},
    }
    assert len(map_candidates([rule], load_rules(), "m").kept) == 1
    bad_examples = {**rule, "examples": {"fires": [{"precipitation": 10}], "quiet": [{}]}}
    (dropped,) = map_candidates([bad_examples], load_rules(), "m").dropped
    assert "did not fire" in dropped.reason
    (dropped,) = map_candidates([{**rule, "colour": "red"}], load_rules(), "m").dropped
    assert dropped.reason == "unknown key 'colour'"
    assert map_candidates(["horn!"], load_rules(), "m").dropped[0].reason == "not a rule object"


def test_the_candidates_file_passes_rules_check(tmp_path: Path) -> None:
    out = _candidates(tmp_path)
    result = RUNNER.invoke(app, ["rules", "check", str(out)])
    assert result.exit_code == 0, result.output
    data = yaml.safe_load(out.read_text())
    assert len(data["rules"]) == 4 and len(data["dropped"]) == 8
    assert {d["reason"].split(":")[0] for d in data["dropped"]} >= {"unobservable condition"}


def test_accept_merges_into_the_base_after_check(tmp_path: Path, base_copy: Path) -> None:
    out = _candidates(tmp_path)
    before = len(load_rules(sorted(base_copy.glob("*.yaml"))))
    result = RUNNER.invoke(
        app, ["rules", "accept", str(out), "--into", str(base_copy), "--reviewer", "erin"]
    )
    assert result.exit_code == 0, result.output
    rules = load_rules(sorted(base_copy.glob("*.yaml")))
    assert len(rules) == before + 4
    merged = [r for r in rules if r.provenance.reviewed == "erin"]
    assert {r.category.value for r in merged} == {"night", "cyclists", "following_distance",
                                                   "weather"}  # fmt: skip
    assert all(r.provenance.source == "llm" for r in merged)
    again = RUNNER.invoke(app, ["rules", "accept", str(out), "--into", str(base_copy)])
    assert again.exit_code == 1 and "duplicate id" in again.output  # nothing merged twice
    assert len(load_rules(sorted(base_copy.glob("*.yaml")))) == before + 4


def test_accept_refuses_a_broken_candidate(tmp_path: Path, base_copy: Path) -> None:
    out = _candidates(tmp_path)
    out.write_text(out.read_text().replace("fog_density >= 50", "fog >= 50"))
    snapshot = {p.name: p.read_text() for p in base_copy.glob("*.yaml")}
    result = RUNNER.invoke(app, ["rules", "accept", str(out), "--into", str(base_copy)])
    assert result.exit_code == 1 and "unknown field 'fog'" in result.output
    assert {p.name: p.read_text() for p in base_copy.glob("*.yaml")} == snapshot
    _, problems = check_rule_files(sorted(base_copy.glob("*.yaml")))
    assert problems == []


def test_rules_over_http(llm_server: Any, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    recorded = json.loads(
        (
            Path(__file__).parents[2] / "src/asildrive/refinement/recordings/rules_claude.json"
        ).read_text()
    )
    monkeypatch.setenv("OPENAI_BASE_URL", llm_server.url)
    llm_server.responses += [
        (200, llm_server.openai_reply('{"rules": []}')),
        (200, llm_server.openai_reply(json.dumps(recorded["answer"]))),
    ]
    out = tmp_path / "c.yaml"
    args = ["rules", "generate", "--category", "night", "--count", "3", "--out", str(out)]
    result = RUNNER.invoke(app, args)
    assert result.exit_code == 0, result.output
    assert "the category night" in llm_server.requests[0]["body"]["messages"][1]["content"]
    assert len(yaml.safe_load(out.read_text())["rules"]) == 4


def test_bad_rule_requests_are_one_line(tmp_path: Path) -> None:
    result = RUNNER.invoke(app, ["rules", "generate", "--category", "space"])
    assert result.exit_code == 2 and "unknown category 'space'" in result.output
    result = RUNNER.invoke(app, ["rules", "generate", "--provider", "offline"])
    assert result.exit_code == 2 and "--provider replay" in result.output
    result = RUNNER.invoke(app, ["rules", "accept", str(tmp_path / "missing.yaml")])
    assert result.exit_code == 2 and "no such candidates file" in result.output
    assert "Traceback" not in result.output
