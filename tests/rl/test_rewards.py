"""Reward terms and the shipped versions V0-V3 against hand-computed values."""

from __future__ import annotations

import dataclasses
import inspect
import math
from pathlib import Path

import pytest

from asildrive.rl.rewards import terms
from asildrive.rl.rewards.terms import GROUPS, TERMS, StepContext
from asildrive.rl.rewards.version import RewardVersionError, load_version, version_names

BASE = StepContext(
    lane_error_m=0.4,
    heading_error_rad=0.1,
    steer=0.2,
    steer_prev=-0.1,
    steer_prev2=0.0,
    sign_change_rate=0.25,
    is_curve=True,
    curvature_1pm=0.04,
    wp_angle_6_rad=0.2,
    wp_angle_12_rad=0.3,
    progress_m=0.4,
)


def test_every_term_has_a_group() -> None:
    assert {group for group, _ in TERMS.values()} == set(GROUPS)


def test_lane_terms_by_hand() -> None:
    assert terms.lane_linear(BASE) == pytest.approx(-0.4)
    assert terms.lane_quadratic(BASE) == pytest.approx(-0.16)
    # V2: the Huber loss with delta = max_lane 2: 0.5 x 0.4^2 inside, slope 2 beyond 2 m
    assert terms.lane_huber_capped(BASE, max_lane=2.0) == pytest.approx(-0.08)
    far = dataclasses.replace(BASE, lane_error_m=5.0)
    assert terms.lane_huber_capped(far, max_lane=2.0) == pytest.approx(-2.0 * (5.0 - 1.0))
    # V3 two-stage at 0.4 m: huber(0.4, 0.5) = 0.08, no hinge yet
    assert terms.lane_two_stage(BASE) == pytest.approx(-0.08)
    # at 0.7 m: huber(0.7, 0.5) = 0.5 x (0.7 - 0.25) = 0.225, hinge 2 x 0.2 = 0.4
    assert terms.lane_two_stage(dataclasses.replace(BASE, lane_error_m=0.7)) == pytest.approx(
        -0.625
    )


def test_smoothness_terms_by_hand() -> None:
    assert terms.steer_change(BASE) == pytest.approx(-0.3)
    assert terms.oscillation_curve_weighted(BASE, curve_weight=2.0) == -2.0  # 0.2 vs -0.1: a change
    assert terms.jerk(BASE) == pytest.approx(-0.4)  # 0.2 - 2 * (-0.1) + 0
    assert terms.jerk_capped(BASE, max_jerk=0.5) == pytest.approx(-0.08)  # 0.5 x 0.4^2
    assert terms.jerk_capped(BASE, max_jerk=0.3) == pytest.approx(-0.3 * (0.4 - 0.15))
    # 1.5 x 0.25 = 0.375 in the curve, inside delta 1: 0.5 x 0.375^2
    assert terms.oscillation_rate(BASE, max_oscillation=1.0, curve_weight=1.5) == pytest.approx(
        -0.0703125
    )
    assert terms.action_derivative(BASE, deadband=0.05, max_jerk=0.5) == pytest.approx(-0.35)


def test_curve_terms_by_hand() -> None:
    # no constant part: 0 when pointing at the waypoint, negative otherwise
    assert terms.anticipation(BASE, lookahead_m=12.0) == pytest.approx(math.cos(0.3) - 1.0)
    aligned = dataclasses.replace(BASE, wp_angle_6_rad=0.0, wp_angle_12_rad=0.0)
    assert terms.anticipation(aligned) == 0.0 and terms.anticipation_adaptive(aligned) == 0.0
    sharp = terms.anticipation_adaptive(BASE, sharp_curvature=0.03)  # |k| 0.04: the 6 m point
    assert sharp == pytest.approx(math.cos(0.2) - 1.0)
    gentle = dataclasses.replace(BASE, curvature_1pm=0.01)
    assert terms.anticipation_adaptive(gentle) == pytest.approx(math.cos(0.3) - 1.0)
    # the curve-survival bonus needs progress through the curve, and no failure
    assert terms.curve_survival(BASE, bonus=0.05, min_progress_m=0.05) == 0.05
    assert terms.curve_survival(dataclasses.replace(BASE, progress_m=0.01)) == 0.0
    assert terms.curve_survival(dataclasses.replace(BASE, is_curve=False)) == 0.0
    assert terms.curve_survival(dataclasses.replace(BASE, off_road=True)) == 0.0
    # feed-forward target: pure pursuit to the 6 m point (sharp bend) 0.2 rad left; the rear
    # axle 3.8 m behind the bumper: x 9.680, y 1.192, curvature 0.02504 1/m, wheel 0.07184 rad,
    # steer -0.05880 (left); steer 0.2 -> -0.2588
    assert terms.pursuit_steer(0.2, 6.0) == pytest.approx(-0.05880, abs=1e-4)
    assert terms.curvature_consistency(BASE, sharp_curvature=0.03) == pytest.approx(
        -0.2588, abs=1e-4
    )
    gentle = dataclasses.replace(BASE, curvature_1pm=0.01)  # the 12 m point, 0.3 rad left
    x, y = 3.8 + 12.0 * math.cos(0.3), 12.0 * math.sin(0.3)
    target = -math.atan(2.875 * 2.0 * y / (x * x + y * y)) / math.radians(70.0)
    assert terms.curvature_consistency(gentle) == pytest.approx(-abs(0.2 - target))
    assert terms.pursuit_steer(0.0, 6.0) == 0.0 and terms.pursuit_steer(math.nan, 6.0) == 0.0
    assert 0.4 < terms.pursuit_steer(-1.5, 6.0) < 1.0  # far to the right: steer right
    # waypoint 17 deg to the left, steering right: counter-steer
    assert terms.counter_steer(BASE, threshold_deg=10.0) == -1.0
    assert terms.counter_steer(dataclasses.replace(BASE, steer=-0.2)) == 0.0
    assert (
        terms.counter_steer(dataclasses.replace(BASE, wp_angle_12_rad=0.1)) == 0.0
    )  # under 10 deg
    assert terms.heading_alignment_curve_weighted(BASE, curve_weight=2.0) == pytest.approx(
        2 * (math.cos(0.1) - 1.0)
    )
    assert terms.survival_gated(BASE, bonus=0.05) == 0.0  # lane error 0.4 >= 0.35
    tracked = dataclasses.replace(BASE, lane_error_m=0.2)
    assert terms.survival_gated(tracked, bonus=0.05) == 0.05
    assert terms.survival_gated(dataclasses.replace(tracked, heading_error_rad=0.4)) == 0.0
    assert terms.survival_gated(dataclasses.replace(tracked, progress_m=0.0)) == 0.0


def test_safety_and_progress_by_hand() -> None:
    assert terms.terminal_failure(dataclasses.replace(BASE, collided=True)) == -100.0
    assert terms.terminal_failure(dataclasses.replace(BASE, off_road=True)) == -100.0
    assert terms.progress(BASE, per_m=1.0) == pytest.approx(0.4)
    assert terms.progress_gated(BASE, per_m=1.0, k=2.0) == pytest.approx(0.4 * math.exp(-1.0))


def test_shipped_versions_have_the_papers_group_weights() -> None:
    assert version_names() == ["v0", "v1", "v2", "v3"]
    expected = {
        "v1": (0.75, 0.80, 0.85, 1.00, 0.25),
        "v2": (0.60, 0.25, 0.90, 1.00, 0.80),
        "v3": (0.75, 0.45, 1.00, 1.00, 0.55),
    }
    for name, weights in expected.items():
        v = load_version(name)
        assert tuple(v.groups[g] for g in GROUPS) == weights
        assert v.parent == f"v{int(name[1]) - 1}"


def test_each_version_adds_to_its_parent_as_appendix_b_lists() -> None:
    names = {v: [t.name for t in load_version(v).terms] for v in ("v0", "v1", "v2", "v3")}
    assert names["v0"] == ["lane_linear", "steer_change", "progress", "terminal_failure"]
    # V1 adds oscillation, jerk and anticipation, the lane penalty turns quadratic; V0's
    # steering-change term stays (the paper adds, it does not remove)
    assert set(names["v1"]) - set(names["v0"]) == {
        "lane_quadratic",
        "oscillation_curve_weighted",
        "jerk",
        "anticipation",
    }
    assert set(names["v0"]) - set(names["v1"]) == {"lane_linear"}
    # V2 caps, rates, adapts the lookahead and adds the curve-survival bonus
    assert set(names["v1"]) - set(names["v2"]) == {
        "lane_quadratic",
        "oscillation_curve_weighted",
        "jerk",
        "anticipation",
    }
    assert set(names["v2"]) - set(names["v1"]) == {
        "lane_huber_capped",
        "oscillation_rate",
        "jerk_capped",
        "anticipation_adaptive",
        "curve_survival",
    }
    # V3 keeps V2's capped jerk, oscillation rate and adaptive anticipation
    assert set(names["v2"]) - set(names["v3"]) == {
        "lane_huber_capped",
        "curve_survival",
        "progress",
    }
    assert set(names["v3"]) - set(names["v2"]) == {
        "lane_two_stage",
        "curvature_consistency",
        "counter_steer",
        "heading_alignment_curve_weighted",
        "survival_gated",
        "progress_gated",
    }


def test_function_defaults_equal_the_shipped_values() -> None:
    for name in version_names():
        for t in load_version(name).terms:
            signature = inspect.signature(TERMS[t.name][1])
            defaults = {k: p.default for k, p in signature.parameters.items() if k != "c"}
            assert dict(t.params) == defaults, (name, t.name)
            assert t.weight == 1.0 and t.origin in ("paper", "ours")


def test_v0_reward_by_hand() -> None:
    # -0.4 (lane) - 0.3 (steer change) + 0.4 (progress), all group weights 1
    assert load_version("v0").reward(BASE) == pytest.approx(-0.3)


def test_v1_reward_by_hand() -> None:
    v1 = load_version("v1")
    smooth = -0.3 - 2.0 - 0.4  # steer change, curve oscillation, jerk
    expected = 0.75 * -0.16 + 0.80 * smooth + 0.85 * (math.cos(0.3) - 1.0) + 0.25 * 0.4
    assert v1.reward(BASE) == pytest.approx(expected)


def test_v2_caps_and_v3_gates() -> None:
    v2, v3 = load_version("v2"), load_version("v3")
    wild = dataclasses.replace(
        BASE, lane_error_m=9.0, steer=1.0, steer_prev=-1.0, steer_prev2=1.0, sign_change_rate=1.0
    )
    # the Huber loss grows linearly past its delta: 2 (9 - 1), 0.5 (4 - 0.25), 1.5 - 0.5
    assert v2.breakdown(wild)["lane_huber_capped"] == pytest.approx(0.60 * -16.0)
    assert v2.breakdown(wild)["jerk_capped"] == pytest.approx(0.25 * -1.875)
    assert v2.breakdown(wild)["oscillation_rate"] == pytest.approx(0.25 * -1.0)
    # V3 pays almost no progress for tracking that bad
    assert v3.breakdown(wild)["progress_gated"] < 1e-6
    good = dataclasses.replace(BASE, lane_error_m=0.05, heading_error_rad=0.02)
    assert v3.breakdown(good)["progress_gated"] == pytest.approx(0.55 * 0.4 * math.exp(-0.14))
    assert v3.breakdown(good)["survival_gated"] == pytest.approx(1.00 * 0.05)
    assert sum(v3.group_totals(good).values()) == pytest.approx(v3.reward(good))


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("version: x\ngroups: {lane_keeping: 1}\nterms: [{term: lane_linear}]\n", "groups must"),
        (
            "version: x\ngroups: {lane_keeping: 1, smoothness: 1, curve_tracking: 1, safety: 1, "
            "progress: 1}\nterms: [{term: wiggle}]\n",
            "unknown reward term 'wiggle' (choose from:",
        ),
        (
            "version: x\ngroups: {lane_keeping: 1, smoothness: 1, curve_tracking: 1, safety: 1, "
            "progress: 1}\nterms: [{term: jerk_capped, params: {max_jeck: 1}}]\n",
            "has no parameter 'max_jeck' (takes: max_jerk)",
        ),
        ("terms: [\n", "malformed YAML"),
        ("colour: red\n", "unknown key 'colour'"),
        (
            "version: x\ngroups: {lane_keeping: 1, smoothness: 1, curve_tracking: 1, safety: 1, "
            "progress: 1}\nterms: [{term: jerk, origin: folklore}]\n",
            "unknown origin 'folklore' (choose from: paper, ours)",
        ),
        (
            "version: x\ngroups: {lane_keeping: 1, smoothness: 1, curve_tracking: 1, safety: 1, "
            "progress: 1}\nterms: [{term: jerk, wieght: 2}]\n",
            "unknown key 'wieght' (valid: term, weight, params, origin)",
        ),
    ],
)
def test_bad_versions_are_one_line_errors(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "mine.yaml"
    path.write_text(text)
    with pytest.raises(RewardVersionError) as info:
        load_version(str(path))
    assert message in str(info.value) and str(path) in str(info.value)


def test_unknown_version_name_lists_the_choices() -> None:
    with pytest.raises(RewardVersionError, match="choose from: v0, v1, v2, v3"):
        load_version("no_such_version")
