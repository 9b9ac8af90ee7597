"""The arbiter's cascade with the paper's numbers: fusion arithmetic, conflicts, veto."""

from __future__ import annotations

import pytest

from asildrive.messages import AgentName, Asil, Recommendation
from asildrive.orchestrator.arbiter import (
    ArbiterConfig,
    conflicts,
    find_veto,
    fuse,
    fusion_weights,
    stopping_distance_m,
)

CFG = ArbiterConfig()


def _rec(agent: AgentName, asil: Asil, speed: float, conf: float, stop: bool = False):
    return Recommendation(agent, asil, speed, confidence=conf, stop=stop, reasoning=("why",))


def _four(safety=20.0, situation=18.0, planning=30.0, behavior=30.0, stops=(False,) * 4):
    return [
        _rec(AgentName.SAFETY, Asil.D, safety, 0.9, stops[0]),
        _rec(AgentName.SITUATION, Asil.C, situation, 0.85, stops[1]),
        _rec(AgentName.PLANNING, Asil.B, planning, 0.8, stops[2]),
        _rec(AgentName.BEHAVIOR, Asil.A, behavior, 0.6, stops[3]),
    ]


def test_paper_weights_without_conflict() -> None:
    recs = _four(30.0, 30.0, 30.0, 30.0)
    weights = fusion_weights(recs, set(), CFG)
    # w = w_base * m_ASIL * c * 1.0
    assert [w.weight for w in weights] == pytest.approx(
        [2.5 * 2.0 * 0.9, 1.5 * 1.5 * 0.85, 1.2 * 1.2 * 0.8, 0.8 * 1.0 * 0.6]
    )
    assert sum(w.share for w in weights) == pytest.approx(1.0)
    assert fuse(recs, CFG).conflicts == ()


def test_conflict_winners_are_the_higher_asil() -> None:
    texts, winners = conflicts(_four(), CFG)
    # safety-planning, safety-behavior, situation-planning, situation-behavior conflict (> 5 km/h)
    assert winners == {AgentName.SAFETY, AgentName.SITUATION}
    assert "safety over planning" in texts and "situation over behavior" in texts
    assert "safety over situation" not in texts  # 20 vs 18 km/h is within tolerance


def test_fusion_hand_computed() -> None:
    fused = fuse(_four(), CFG)
    w_s, w_c = 2.5 * 2.0 * 0.9 * 1.3, 1.5 * 1.5 * 0.85 * 1.3
    w_b, w_a = 1.2 * 1.2 * 0.8, 0.8 * 1.0 * 0.6
    expected = (w_s * 20 + w_c * 18 + w_b * 30 + w_a * 30) / (w_s + w_c + w_b + w_a)
    assert fused.target_speed_kmh == pytest.approx(expected)
    assert fused.target_speed_kmh == pytest.approx(21.138, abs=1e-3)
    assert [w.conflict_bonus for w in fused.weights] == [1.3, 1.3, 1.0, 1.0]


def test_stop_recommendation_counts_as_zero_and_conflicts() -> None:
    recs = _four(stops=(False, False, False, True))
    fused = fuse(recs, CFG)
    assert "safety over behavior" in fused.conflicts
    shares = {w.agent: w.share for w in fused.weights}
    moving = (
        20 * shares[AgentName.SAFETY]
        + 18 * shares[AgentName.SITUATION]
        + 30 * shares[AgentName.PLANNING]
    )
    assert fused.target_speed_kmh == pytest.approx(moving)


def test_veto_only_for_asil_d_or_c_above_threshold() -> None:
    assert find_veto(_four(stops=(True, False, False, False)), CFG).agent is AgentName.SAFETY
    assert find_veto(_four(stops=(False, True, False, False)), CFG).agent is AgentName.SITUATION
    assert find_veto(_four(stops=(False, False, True, True)), CFG) is None  # B and A cannot veto
    weak = [_rec(AgentName.SITUATION, Asil.C, 0.0, 0.8, True)]  # not strictly above 0.8
    assert find_veto(weak, CFG) is None
    both = _four(stops=(True, True, False, False))
    assert find_veto(both, CFG).asil is Asil.D  # the higher ASIL speaks


def test_zero_confidence_everywhere_takes_the_slowest() -> None:
    recs = [_rec(AgentName.SAFETY, Asil.D, 12.0, 0.0), _rec(AgentName.PLANNING, Asil.B, 30, 0.0)]
    assert fuse(recs, CFG).target_speed_kmh == 12.0


def test_stopping_distance() -> None:
    assert stopping_distance_m(10.0, 2.5, 3.0) == pytest.approx(23.0)
