# V3, after the critique of V2 (paper, Appendix B): V2's terms with a curvature-consistency
# reward (a feed-forward steering target from the waypoint angle), a counter-steer penalty
# beyond 10 deg, progress gated by exp(-k (lane_err + heading_err)), the survival bonus only
# while lane error < 0.35 and heading error < 0.3, a two-stage lane penalty (Huber near the
# centre, a hinge beyond 0.5 m), a curve-weighted heading-alignment reward; weights 0.75 /
# 0.45 / 1.00 / 1.00 / 0.55. V2's capped jerk, oscillation rate and adaptive anticipation stay.
version: v3
parent: v2
description: Curvature consistency, counter-steer penalty, gated progress and survival, two-stage lane penalty.
groups: {lane_keeping: 0.75, smoothness: 0.45, curve_tracking: 1.00, safety: 1.00, progress: 0.55}
terms:
  # Huber delta 0.5 up to the hinge, hinge slope 2 per metre (both ours: the paper gives none)
  - {term: lane_two_stage, weight: 1.0, origin: paper, params: {delta: 0.5, hinge_at: 0.5, hinge_slope: 2.0}}
  - {term: steer_change, weight: 1.0, origin: paper}
  - {term: oscillation_rate, weight: 1.0, origin: paper, params: {max_oscillation: 1.0, curve_weight: 1.5}}
  - {term: jerk_capped, weight: 1.0, origin: paper, params: {max_jerk: 0.5}}
  - {term: anticipation_adaptive, weight: 1.0, origin: paper, params: {sharp_curvature: 0.03}}
  # target: the pure-pursuit steer to the waypoint (ours: the paper gives no law; a fixed gain
  # of 2 on the angle punished the lane-tracking steer 0.2 a curve step, see terms.py)
  - {term: curvature_consistency, weight: 1.0, origin: paper, params: {sharp_curvature: 0.03}}
  - {term: counter_steer, weight: 1.0, origin: paper, params: {threshold_deg: 10.0}}
  # curve_weight 2 (ours)
  - {term: heading_alignment_curve_weighted, weight: 1.0, origin: paper, params: {curve_weight: 2.0}}
  - {term: survival_gated, weight: 1.0, origin: paper, params: {bonus: 0.05, max_lane: 0.35, max_heading: 0.3, min_progress_m: 0.05}}
  # k = 2 per metre-plus-radian: quality 0.82 at 0.1 m and 0 rad (ours: the paper gives no k)
  - {term: progress_gated, weight: 1.0, origin: paper, params: {per_m: 1.0, k: 2.0}}
  - {term: terminal_failure, weight: 1.0, origin: paper, params: {collision: 100.0, off_road: 100.0}}
provenance: {source: llm, model: gpt-5.2, reviewed: human}
