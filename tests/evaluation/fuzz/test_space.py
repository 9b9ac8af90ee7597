"""The fuzzer's parameter spaces: defaults are the template's, samples and mutations stay in
range and are seeded, and a vector becomes a scenario file ``asildrive run`` loads."""

from __future__ import annotations

import random
from pathlib import Path

import pytest
import yaml

from asildrive.evaluation.fuzz.run import DEFAULT_TEMPLATES
from asildrive.evaluation.fuzz.search import Record, Search
from asildrive.evaluation.fuzz.space import build_scenario, scenario_document, template_space
from asildrive.world.scenario import load_scenario


@pytest.mark.parametrize("template", DEFAULT_TEMPLATES)
def test_defaults_are_the_template_and_samples_stay_in_range(template: str) -> None:
    space = template_space(template)
    defaults = space.defaults()
    assert space.contains(defaults) and space.changed(defaults) == []
    sc = load_scenario(template)
    built = build_scenario(space, defaults)
    assert built.hazard == sc.hazard and dict(built.hazard_params) == dict(sc.hazard_params)
    assert built.traffic == sc.traffic and built.weather == sc.weather
    assert built.faults == sc.faults and built.ego_speed_kmh == sc.ego_speed_kmh
    rng = random.Random(1)
    vector = defaults
    for _ in range(200):
        assert space.contains(space.uniform(rng))
        vector = space.mutate(vector, rng)
        assert space.contains(vector), vector
    build_scenario(space, vector)  # a valid scenario


def test_mutation_and_search_are_seeded(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr("asildrive.evaluation.fuzz.search.SEED_CORPUS", 6)
    space = template_space("lead_vehicle_emergency_brake")
    a = [space.mutate(space.defaults(), random.Random(7)) for _ in range(3)]
    assert a[0] == a[1] == a[2] and a[0] != space.defaults()
    spaces = {t: template_space(t) for t in ("night_cyclist", "red_light_heavy_rain")}

    def run(seed: int) -> list:
        search = Search(spaces, seed, "guided")
        out = []
        for g in range(3):
            props = search.propose(6)
            out += [(p.template, dict(p.vector), p.parent) for p in props]
            fails = ("red_light__red_light_heavy_rain__J1",) if g == 0 else ()
            search.observe(
                [
                    Record(f"s{g}{k}", p.template, p.vector, 0.1 * k, fails if k == 0 else ())
                    for k, p in enumerate(props)
                ]
            )
        return out

    assert run(3) == run(3) and run(3) != run(4)
    assert any(parent for _, _, parent in run(3))  # later generations mutate parents


def test_a_vector_is_a_scenario_file_run_loads(tmp_path: Path) -> None:
    space = template_space("sensor_dropout", steps=120)
    vector = space.uniform(random.Random(3))
    vector["fault0.kind"] = "camera_frozen"
    doc = scenario_document(space, vector)
    path = tmp_path / "finding.yaml"
    path.write_text("# header\n" + yaml.safe_dump(doc, sort_keys=False))
    sc = load_scenario(str(path), vector["seed"])
    assert sc.steps == 120 and sc.weather == vector["weather"] and sc.hazard == "sensor_fault"
    assert sc.faults[0].fault.value == "camera_frozen"
    assert sc.traffic.vehicles == vector["traffic.vehicles"]
    assert sc.hazard_params["lead_gap_m"] == pytest.approx(vector["hazard.lead_gap_m"])


def test_the_guided_search_sends_children_where_failures_are(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr("asildrive.evaluation.fuzz.search.SEED_CORPUS", 4)
    spaces = {t: template_space(t) for t in ("heavy_rain", "red_light_heavy_rain")}
    search = Search(spaces, 0, "guided")
    records = []
    for k in range(40):  # red light: always brakes hard, never fails; heavy rain: fails often
        template = "red_light_heavy_rain" if k % 2 else "heavy_rain"
        fails = (f"crosswalk_yield__heavy_rain__J{k}",) if template == "heavy_rain" else ()
        vector = spaces[template].uniform(random.Random(k))
        records.append(Record(f"s{k}", template, vector, 2.0 if k % 2 else 0.5, fails))
    search.observe(records)
    weights = dict(zip(search.templates, search.template_weights(), strict=True))
    assert weights["heavy_rain"] > 10 * weights["red_light_heavy_rain"]
    children = [p for p in search.propose(40) if p.parent]
    assert sum(p.template == "heavy_rain" for p in children) > 0.8 * len(children)
    assert search.fitness(records[1]) == pytest.approx(0.0)  # no worse than its template


def test_every_vector_is_a_survivable_start() -> None:
    """The two unavoidable 'findings' of the first run (48.6 km/h 18 m before the works, 42 km/h
    9 m behind a 3 m/s cyclist) are no longer proposed: the speed is capped to the gap."""
    import random

    from asildrive.evaluation.fuzz.space import survivable_speed_kmh, template_space

    assert survivable_speed_kmh("blocked_lane", {"gap_m": 18.12}) < 48.57
    assert survivable_speed_kmh("cyclist_ahead", {"gap_m": 8.97, "speed_mps": 2.96}) < 42.41
    assert survivable_speed_kmh("close_lead", {"gap_m": 10.0}) is None
    rng = random.Random(0)
    for template in ("blocked_lane", "night_cyclist", "lead_vehicle_emergency_brake"):
        space = template_space(template)
        assert space.repair(space.defaults()) == space.defaults()  # the templates are fine
        for _ in range(50):
            v = space.mutate(space.uniform(rng), rng)
            params = {
                k: v[f"hazard.{k}"] for k in space.scenario.hazard_params if f"hazard.{k}" in v
            }
            params = {**space.scenario.hazard_params, **params}
            cap = survivable_speed_kmh(space.scenario.hazard, params)
            assert cap is None or v["ego.speed_kmh"] <= cap + 1e-9
