"""Rule files: loading, validation, and problems reported as file:line: message."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from asildrive.knowledge.actions import Action
from asildrive.knowledge.rules import (
    Category,
    Provenance,
    RuleBaseError,
    RuleProblem,
    Severity,
    check_rule_files,
    load_rules,
)
from asildrive.messages import DrivingMode, TrafficLightState

# one valid rule; the comments are the line numbers in a file that holds only this rule
RULE = """\
  - id: 53
    name: heavy_rain_slow_down
    category: weather
    severity: high
    rationale: Wet roads double the braking distance.
    condition: "precipitation >= 60 and ego_speed_kmh > 15"
    action: {type: speed_factor, factor: 0.5}
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires: [{precipitation: 80, ego_speed_kmh: 30}]
      quiet: [{precipitation: 10, ego_speed_kmh: 30}, {precipitation: .nan}]
"""
# line 1 is "rules:", so: id 2, name 3, category 4, severity 5, rationale 6, condition 7,
# action 8, provenance 9, examples 10, fires 11, quiet 12

OTHER = """\
  - id: 75
    category: intersections
    severity: critical
    rationale: Stop when cross traffic cannot be seen.
    condition: "approaching_intersection and not cross_traffic_observable"
    action: stop
    provenance: {source: human, reviewed: human}
    examples: {fires: [{approaching_intersection: true, cross_traffic_observable: false}], quiet: [{approaching_intersection: false}]}
"""  # noqa: E501


def write(tmp_path: Path, *rules: str, name: str = "rules.yaml") -> Path:
    path = tmp_path / name
    path.write_text("rules:\n" + "".join(rules), encoding="utf-8")
    return path


def problems(*paths: Path) -> list[RuleProblem]:
    return check_rule_files(paths)[1]


def only_problem(*paths: Path) -> RuleProblem:
    found = problems(*paths)
    assert len(found) == 1, [str(p) for p in found]
    return found[0]


def line_of(path: Path, needle: str, nth: int = 0) -> int:
    hits = [n for n, text in enumerate(path.read_text().splitlines(), 1) if needle in text]
    return hits[nth]


# --- valid files ---------------------------------------------------------------------------------


def test_valid_file_loads(tmp_path: Path) -> None:
    path = write(tmp_path, RULE)
    rules, found = check_rule_files([path])
    assert found == []
    (rule,) = rules
    assert rule.id == 53
    assert rule.name == "heavy_rain_slow_down"
    assert rule.category is Category.WEATHER
    assert rule.severity is Severity.HIGH
    assert rule.rationale == "Wet roads double the braking distance."
    assert rule.condition == "precipitation >= 60 and ego_speed_kmh > 15"
    assert rule.tree.fields() == {"precipitation", "ego_speed_kmh"}
    assert rule.action == Action("speed_factor", {"factor": 0.5}, DrivingMode.CAUTIOUS)
    assert not rule.is_stop
    assert rule.provenance == Provenance("llm", "claude-sonnet", "human")
    assert rule.fires == ({"precipitation": 80.0, "ego_speed_kmh": 30.0},)
    assert rule.quiet[0] == {"precipitation": 10.0, "ego_speed_kmh": 30.0}
    assert rule.quiet[1] == {"precipitation": None}  # .nan is unknown
    assert rule.file == str(path)
    assert rule.line == 2
    assert rule.fields() == {"precipitation", "ego_speed_kmh", "speed_limit_kmh"}


def test_two_files_load_in_order(tmp_path: Path) -> None:
    a = write(tmp_path, RULE, name="a.yaml")
    b = write(tmp_path, OTHER, name="b.yaml")
    rules = load_rules([a, b])
    assert [r.id for r in rules] == [53, 75]
    other = rules[1]
    assert other.name == "rule_75"  # name is optional
    assert other.provenance == Provenance("human", "", "human")
    assert other.is_stop
    assert other.category is Category.INTERSECTIONS


def test_enum_and_bool_example_values(tmp_path: Path) -> None:
    text = (
        RULE.replace(
            '"precipitation >= 60 and ego_speed_kmh > 15"', "\"light_state == 'red' and is_night\""
        )
        .replace("{precipitation: 80, ego_speed_kmh: 30}", "{light_state: red, is_night: true}")
        .replace(
            "{precipitation: 10, ego_speed_kmh: 30}, {precipitation: .nan}",
            "{light_state: red, is_night: false}",
        )
    )
    (rule,) = load_rules([write(tmp_path, text)])
    assert rule.fires == ({"light_state": TrafficLightState.RED, "is_night": True},)


def test_unknown_example_value_fires_a_stop_rule(tmp_path: Path) -> None:
    text = RULE.replace("{type: speed_factor, factor: 0.5}", "stop").replace(
        "fires: [{precipitation: 80, ego_speed_kmh: 30}]",
        "fires: [{precipitation: 80, ego_speed_kmh: 30}, {precipitation: .nan, ego_speed_kmh: 30}]",
    )
    assert problems(write(tmp_path, text)) == []


# --- problems at the right line ------------------------------------------------------------------


def test_unknown_field_in_condition_reports_the_condition_line(tmp_path: Path) -> None:
    path = write(tmp_path, RULE.replace("ego_speed_kmh > 15", "ego_sped_kmh > 15"))
    problem = only_problem(path)
    assert problem.file == str(path)
    assert problem.line == 7
    assert "unknown field 'ego_sped_kmh'" in problem.message
    assert "did you mean 'ego_speed_kmh'" in problem.message
    assert problem.message.startswith("rule 53: condition column 25:")
    assert str(problem) == f"{path}:7: {problem.message}"


def test_malformed_expression(tmp_path: Path) -> None:
    path = write(
        tmp_path, RULE.replace('"precipitation >= 60 and ego_speed_kmh > 15"', '"speed >"')
    )
    problem = only_problem(path)
    assert problem.line == 7
    assert "condition column" in problem.message


@pytest.mark.parametrize(
    "condition", ['"precipitation >"', '"(is_night"', '"is_night is_curve"', '""', "42"]
)
def test_bad_conditions_are_problems(tmp_path: Path, condition: str) -> None:
    path = write(tmp_path, RULE.replace('"precipitation >= 60 and ego_speed_kmh > 15"', condition))
    assert only_problem(path).line == 7


def test_multi_line_condition_reports_its_key_line(tmp_path: Path) -> None:
    text = RULE.replace(
        '"precipitation >= 60 and ego_speed_kmh > 15"',
        ">-\n      precipitation >= 60 and\n      ego_sped_kmh > 15",
    )
    path = write(tmp_path, text)
    assert only_problem(path).line == line_of(path, "condition:")


def test_unsupported_action_horn(tmp_path: Path) -> None:
    path = write(tmp_path, RULE.replace("{type: speed_factor, factor: 0.5}", "{type: horn}"))
    problem = only_problem(path)
    assert problem.line == 8
    assert "unsupported" in problem.message
    assert "speed_factor" in problem.message


def test_unsupported_action_block_style(tmp_path: Path) -> None:
    path = write(
        tmp_path, RULE.replace("{type: speed_factor, factor: 0.5}", "\n      type: flash_lights")
    )
    problem = only_problem(path)
    assert problem.line in (line_of(path, "action:"), line_of(path, "type: flash_lights"))
    assert "unsupported" in problem.message


def test_bad_action_parameter(tmp_path: Path) -> None:
    path = write(tmp_path, RULE.replace("factor: 0.5}", "factor: 1.5}"))
    problem = only_problem(path)
    assert problem.line == 8
    assert "(0, 1]" in problem.message


def test_duplicate_id_across_two_files(tmp_path: Path) -> None:
    a = write(tmp_path, OTHER, RULE, name="a.yaml")
    first_line = line_of(a, "id: 53")
    b = write(
        tmp_path,
        RULE.replace("ego_speed_kmh > 15", "ego_speed_kmh > 20"),
        name="b.yaml",
    )
    problem = only_problem(a, b)
    assert problem.file == str(b)
    assert problem.line == 2
    assert "duplicate id 53" in problem.message
    assert f"first defined at {a}:{first_line}" in problem.message
    assert first_line == 10


def test_missing_required_key(tmp_path: Path) -> None:
    path = write(tmp_path, OTHER, RULE.replace("    severity: high\n", ""))
    problem = only_problem(path)
    assert problem.line == line_of(path, "id: 53")
    assert "missing key 'severity'" in problem.message
    assert problem.message.startswith("rule 53:")


@pytest.mark.parametrize(
    "key", ["id", "category", "condition", "action", "severity", "rationale", "provenance"]
)
def test_every_required_key_is_required(tmp_path: Path, key: str) -> None:
    lines = [line for line in RULE.splitlines(keepends=True) if not line.startswith(f"  - {key}:")]
    lines = [line for line in lines if not line.startswith(f"    {key}:")]
    if key == "id":
        lines[0] = "  - " + lines[0].lstrip()
    path = write(tmp_path, "".join(lines))
    assert any(f"missing key {key!r}" in p.message for p in problems(path))
    assert all(p.line == 2 for p in problems(path))


def test_missing_examples(tmp_path: Path) -> None:
    text = RULE.split("    examples:")[0]
    assert "missing key 'examples'" in only_problem(write(tmp_path, text)).message


def test_unknown_key(tmp_path: Path) -> None:
    text = RULE.replace("    rationale:", "    priority: 3\n    rationale:")
    path = write(tmp_path, text)
    problem = only_problem(path)
    assert problem.line == 6
    assert "unknown key 'priority'" in problem.message


def test_bad_category(tmp_path: Path) -> None:
    path = write(tmp_path, RULE.replace("category: weather", "category: weathr"))
    problem = only_problem(path)
    assert problem.line == 4
    assert "unknown category 'weathr'" in problem.message
    for category in Category:
        assert category.value in problem.message


def test_bad_severity(tmp_path: Path) -> None:
    problem = only_problem(write(tmp_path, RULE.replace("severity: high", "severity: urgent")))
    assert problem.line == 5
    assert "unknown severity 'urgent'" in problem.message


@pytest.mark.parametrize("rule_id", ["0", "1000", "'53'", "true", "5.5", "-1"])
def test_bad_id(tmp_path: Path, rule_id: str) -> None:
    problem = only_problem(write(tmp_path, RULE.replace("id: 53", f"id: {rule_id}")))
    assert problem.line == 2
    assert "id must be an integer in 1..999" in problem.message


@pytest.mark.parametrize("rationale", ['""', '"   "', '"two\\nlines"', "[a, b]"])
def test_bad_rationale(tmp_path: Path, rationale: str) -> None:
    text = RULE.replace(
        "rationale: Wet roads double the braking distance.", f"rationale: {rationale}"
    )
    problem = only_problem(write(tmp_path, text))
    assert problem.line == 6
    assert "rationale" in problem.message


@pytest.mark.parametrize("provenance", ["{source: llm}", "llm", "{reviewed: human}"])
def test_bad_provenance(tmp_path: Path, provenance: str) -> None:
    text = RULE.replace("{source: llm, model: claude-sonnet, reviewed: human}", provenance)
    problem = only_problem(write(tmp_path, text))
    assert problem.line == 9
    assert "provenance" in problem.message


def test_several_problems_in_one_rule_are_all_reported(tmp_path: Path) -> None:
    text = RULE.replace("category: weather", "category: weathr").replace(
        "ego_speed_kmh > 15", "ego_sped_kmh > 15"
    )
    found = problems(write(tmp_path, text))
    assert sorted(p.line for p in found) == [4, 7]


def test_a_bad_rule_does_not_hide_a_good_one(tmp_path: Path) -> None:
    path = write(tmp_path, RULE.replace("category: weather", "category: weathr"), OTHER)
    rules, found = check_rule_files([path])
    assert [r.id for r in rules] == [75]
    assert len(found) == 1


# --- examples ------------------------------------------------------------------------------------


def test_fires_example_that_stays_quiet(tmp_path: Path) -> None:
    text = RULE.replace(
        "fires: [{precipitation: 80, ego_speed_kmh: 30}]",
        "fires: [{precipitation: 80, ego_speed_kmh: 30}, {precipitation: 20, ego_speed_kmh: 30}]",
    )
    problem = only_problem(write(tmp_path, text))
    assert problem.message == "rule 53: example fires[1] did not fire"
    assert problem.line == 11


def test_quiet_example_that_fires_flow_style(tmp_path: Path) -> None:
    text = RULE.replace(
        "    examples:\n      fires: [{precipitation: 80, ego_speed_kmh: 30}]\n"
        "      quiet: [{precipitation: 10, ego_speed_kmh: 30}, {precipitation: .nan}]\n",
        "    examples: {fires: [{precipitation: 80, ego_speed_kmh: 30}],"
        " quiet: [{precipitation: 90, ego_speed_kmh: 30}]}\n",
    )
    problem = only_problem(write(tmp_path, text))
    assert problem.message == "rule 53: example quiet[0] fired"
    assert problem.line == 10


def test_quiet_example_that_fires_block_style(tmp_path: Path) -> None:
    text = RULE.replace("quiet: [{precipitation: 10,", "quiet: [{precipitation: 90,")
    problem = only_problem(write(tmp_path, text))
    assert problem.message == "rule 53: example quiet[0] fired"
    assert problem.line in (10, 12)


def test_example_naming_an_unknown_field(tmp_path: Path) -> None:
    text = RULE.replace("fires: [{precipitation: 80,", "fires: [{precip: 80,")
    problem = only_problem(write(tmp_path, text))
    assert "example names unknown field 'precip'" in problem.message
    assert problem.line == 11


@pytest.mark.parametrize(
    ("example", "needle"),
    [
        ("{precipitation: red, ego_speed_kmh: 30}", "must be number"),
        ("{precipitation: true, ego_speed_kmh: 30}", "must be number"),
        ("{light_state: purple}", "is not one of"),
        ("{is_night: 1}", "must be bool"),
        ("5", "mapping of field: value"),
    ],
)
def test_bad_example_values(tmp_path: Path, example: str, needle: str) -> None:
    text = RULE.replace("fires: [{precipitation: 80, ego_speed_kmh: 30}]", f"fires: [{example}]")
    problem = only_problem(write(tmp_path, text))
    assert needle in problem.message
    assert problem.line == 11


@pytest.mark.parametrize(
    "examples",
    ["{fires: [{precipitation: 80, ego_speed_kmh: 30}]}", "{quiet: [], fires: []}", "[]"],
)
def test_examples_need_fires_and_quiet(tmp_path: Path, examples: str) -> None:
    head = RULE.split("    examples:")[0]
    found = problems(write(tmp_path, head + f"    examples: {examples}\n"))
    assert found
    assert all(p.line == 10 and "examples" in p.message for p in found)


# --- duplicates by meaning -----------------------------------------------------------------------


def _twin(condition: str, rule_id: int = 54) -> str:
    return RULE.replace("id: 53", f"id: {rule_id}").replace(
        '"precipitation >= 60 and ego_speed_kmh > 15"', f'"{condition}"'
    )


@pytest.mark.parametrize(
    "condition",
    [
        "precipitation >= 60 and ego_speed_kmh > 15",
        "ego_speed_kmh > 15 and precipitation >= 60",
        "(ego_speed_kmh > 15) and (precipitation >= 60)",
    ],
)
def test_same_condition_and_action(tmp_path: Path, condition: str) -> None:
    path = write(tmp_path, RULE, _twin(condition))
    problem = only_problem(path)
    assert problem.line == 13
    assert problem.message == "rule 54 has the same condition and action as rule 53"


def test_same_condition_and_action_across_files(tmp_path: Path) -> None:
    a = write(tmp_path, RULE, name="a.yaml")
    b = write(tmp_path, _twin("ego_speed_kmh > 15 and precipitation >= 60"), name="b.yaml")
    problem = only_problem(a, b)
    assert (problem.file, problem.line) == (str(b), 2)


def test_same_condition_different_action_is_fine(tmp_path: Path) -> None:
    twin = _twin("precipitation >= 60 and ego_speed_kmh > 15").replace("factor: 0.5", "factor: 0.6")
    assert problems(write(tmp_path, RULE, twin)) == []


def test_different_condition_same_action_is_fine(tmp_path: Path) -> None:
    assert (
        problems(write(tmp_path, RULE, _twin("precipitation >= 70 and ego_speed_kmh > 15"))) == []
    )


# --- files that are not rule files ---------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "line"),
    [('rules: [\n  - id: 1\n    condition: "speed >"\n', 2), ("not: [valid\n", None)],
)
def test_malformed_yaml(tmp_path: Path, text: str, line: int | None) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(text, encoding="utf-8")
    problem = only_problem(path)
    assert problem.file == str(path)
    assert "malformed YAML" in problem.message
    if line is None:
        assert problem.line in (1, 2)
    else:
        assert problem.line == line


def test_malformed_yaml_line_deep_in_a_file(tmp_path: Path) -> None:
    path = write(tmp_path, RULE, "  - id: [unclosed\n")
    problem = only_problem(path)
    assert "malformed YAML" in problem.message
    assert problem.line >= 13


@pytest.mark.parametrize("text", ["foo: 1\n", "rules: 3\n", "", "- id: 1\n", "rules:\n"])
def test_no_top_level_rules_list(tmp_path: Path, text: str) -> None:
    path = tmp_path / "empty.yaml"
    path.write_text(text, encoding="utf-8")
    problem = only_problem(path)
    assert problem.line == 1
    assert "expected a top-level 'rules:' list" in problem.message


def test_empty_rules_list_is_fine(tmp_path: Path) -> None:
    path = tmp_path / "none.yaml"
    path.write_text("rules: []\n", encoding="utf-8")
    assert check_rule_files([path]) == ([], [])


def test_binary_file(tmp_path: Path) -> None:
    path = tmp_path / "binary.yaml"
    path.write_bytes(b"\xff\xfe\x00\x01rules\x80\x81")
    problem = only_problem(path)
    assert problem.line == 1
    assert "cannot read file" in problem.message


@pytest.mark.parametrize("kind", ["missing", "directory"])
def test_unreadable_file(tmp_path: Path, kind: str) -> None:
    path = tmp_path / "x.yaml"
    if kind == "directory":
        path.mkdir()
    problem = only_problem(path)
    assert (problem.file, problem.line) == (str(path), 1)
    assert "cannot read file" in problem.message


def test_rule_that_is_not_a_mapping_is_a_problem(tmp_path: Path) -> None:
    path = write(tmp_path, "  - just a string\n")
    problem = only_problem(path)
    assert "each rule must be a mapping" in problem.message


def test_rule_that_is_not_a_mapping_reports_its_line(tmp_path: Path) -> None:
    path = write(tmp_path, RULE, "  - just a string\n")
    assert only_problem(path).line == 13


def test_unterminated_in_list_is_a_problem_not_a_crash(tmp_path: Path) -> None:
    path = write(
        tmp_path, RULE.replace('"precipitation >= 60 and ego_speed_kmh > 15"', '"light_state in ["')
    )
    assert only_problem(path).line == 7


# --- security ------------------------------------------------------------------------------------


def test_code_in_a_condition_is_rejected_and_not_run(tmp_path: Path) -> None:
    marker = tmp_path / "pwned_rules"
    condition = f"\"__import__('os').system('touch {marker}')\""
    path = write(tmp_path, RULE.replace('"precipitation >= 60 and ego_speed_kmh > 15"', condition))
    problem = only_problem(path)
    assert problem.line == 7
    assert "condition" in problem.message
    with pytest.raises(RuleBaseError):
        load_rules([path])
    assert not marker.exists()


@pytest.mark.parametrize(
    "condition",
    ["\"exec('1')\"", "\"open('x')\"", '"().__class__"', '"ego_speed_kmh.__class__"'],
)
def test_other_code_in_conditions_is_rejected(tmp_path: Path, condition: str) -> None:
    path = write(tmp_path, RULE.replace('"precipitation >= 60 and ego_speed_kmh > 15"', condition))
    assert only_problem(path).line == 7


def test_python_yaml_tags_are_not_constructed(tmp_path: Path) -> None:
    marker = tmp_path / "pwned_yaml"
    path = tmp_path / "tag.yaml"
    path.write_text(
        f'rules:\n  - id: !!python/object/apply:os.system ["touch {marker}"]\n', encoding="utf-8"
    )
    problem = only_problem(path)
    assert "malformed YAML" in problem.message
    assert problem.line == 2
    assert not marker.exists()


# --- load_rules ----------------------------------------------------------------------------------


def test_load_rules_raises_with_problems(tmp_path: Path) -> None:
    bad = write(tmp_path, RULE.replace("category: weather", "category: weathr"), name="bad.yaml")
    good = write(tmp_path, OTHER, name="good.yaml")
    with pytest.raises(RuleBaseError) as info:
        load_rules([good, bad])
    assert len(info.value.problems) == 1
    problem = info.value.problems[0]
    assert isinstance(problem, RuleProblem)
    assert (problem.file, problem.line) == (str(bad), 4)
    assert str(info.value) == str(problem)
    assert isinstance(info.value, ValueError)


def test_load_rules_returns_good_rules(tmp_path: Path) -> None:
    rules = load_rules([write(tmp_path, RULE, OTHER)])
    assert [r.id for r in rules] == [53, 75]
    assert not math.isnan(rules[0].fires[0]["precipitation"])
