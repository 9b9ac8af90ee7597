"""Collision dedupe (Leaderboard 2.0 CollisionTest) and our at-fault rule."""

from __future__ import annotations

from asildrive.evaluation.leaderboard.collisions import CollisionLog, at_fault


def test_same_actor_2_s_later_1_m_away_counts_once() -> None:
    log = CollisionLog()
    assert log.add(10.0, 7, "vehicle", 0.0, 0.0)
    assert not log.add(12.0, 7, "vehicle", 1.0, 0.0)
    assert log.counts["vehicle"] == 1


def test_same_actor_6_s_later_counts_again_once_the_ego_is_5_m_away() -> None:
    log = CollisionLog()
    log.add(10.0, 7, "vehicle", 0.0, 0.0)
    assert log.add(16.0, 7, "vehicle", 6.0, 0.0)
    assert log.counts["vehicle"] == 2


def test_same_actor_6_s_later_at_the_same_place_is_dropped_by_the_5_m_radius() -> None:
    log = CollisionLog()
    log.add(10.0, 7, "vehicle", 0.0, 0.0)
    assert not log.add(16.0, 7, "vehicle", 1.0, 0.0)


def test_same_actor_within_5_s_but_far_away_is_dropped_by_the_id_memory() -> None:
    log = CollisionLog()
    log.add(10.0, 7, "vehicle", 0.0, 0.0)
    assert not log.add(14.0, 7, "vehicle", 20.0, 0.0)


def test_another_actor_counts() -> None:
    log = CollisionLog()
    log.add(10.0, 7, "vehicle", 0.0, 0.0)
    assert log.add(11.0, 8, "pedestrian", 6.0, 0.0)
    assert log.counts == {"vehicle": 1, "pedestrian": 1, "static": 0}


def test_the_radius_is_forgotten_once_the_ego_drove_away() -> None:
    log = CollisionLog()
    log.add(10.0, 7, "vehicle", 0.0, 0.0)
    log.update(11.0, 6.0, 0.0)  # more than 5 m away: forgotten
    assert log.add(11.5, 8, "static", 1.0, 0.0)


def test_standing_ego_collision_is_not_counted_as_the_source_does() -> None:
    log = CollisionLog()
    assert not log.add(1.0, 7, "vehicle", 0.0, 0.0, ego_speed_mps=0.05)
    assert log.add(1.1, 7, "vehicle", 0.0, 0.0, ego_speed_mps=2.0)


def test_cyclists_count_as_vehicles_and_other_actors_not_at_all() -> None:
    log = CollisionLog()
    assert log.add(0.0, 3, "cyclist", 0.0, 0.0)
    assert not log.add(20.0, 4, "other", 50.0, 0.0)
    assert log.counts["vehicle"] == 1 and len(log.events) == 1


def ticks(until: float) -> list[float]:
    return [round(0.05 * i, 2) for i in range(round(until / 0.05) + 1)]


def test_not_at_fault_after_standing_half_a_second() -> None:
    t = ticks(2.0)
    v = [5.0 if s < 1.4 else 0.0 for s in t]  # stood from 1.40 s; contact at 2.0 s
    assert not at_fault(t, v, 2.0, contact_x_m=2.0, ego_length_m=4.5)
    v = [5.0 if s < 1.6 else 0.0 for s in t]  # stood only 0.4 s
    assert at_fault(t, v, 2.0, contact_x_m=2.0, ego_length_m=4.5)


def test_not_at_fault_when_hit_on_the_rear_third() -> None:
    t = ticks(2.0)
    v = [5.0] * len(t)
    assert not at_fault(t, v, 2.0, contact_x_m=-1.0, ego_length_m=4.5)  # behind -0.75 m
    assert at_fault(t, v, 2.0, contact_x_m=-0.5, ego_length_m=4.5)


def test_at_fault_without_half_a_second_of_history() -> None:
    t = [0.0, 0.05, 0.1]
    assert at_fault(t, [0.0, 0.0, 0.0], 0.15, contact_x_m=2.0, ego_length_m=4.5)
