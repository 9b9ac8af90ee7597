# V3, after the critique of V2 (paper, Appendix B): curvature-consistency reward with a
# feed-forward steering target from the waypoint angle, counter-steer penalty beyond 10 deg,
# progress gated by exp(-k (lane_err + heading_err)), survival bonus only when lane error < 0.35
# and heading error < 0.3, two-stage lane penalty (Huber near the centre, hinge beyond 0.5),
# curve-weighted heading alignment; weights 0.75 / 0.45 / 1.00 / 1.00 / 0.55.
version: v3
parent: v2
description: Curvature consistency, counter-steer penalty, gated progress and survival, two-stage lane penalty.
groups: {lane_keeping: 0.75, smoothness: 0.45, curve_tracking: 1.00, safety: 1.00, progress: 0.55}
terms:
  - {term: lane_two_stage, weight: 1.0, params: {delta: 0.25, hinge_at: 0.5, hinge_slope: 2.0, max_lane: 2.0}}
  - {term: action_derivative, weight: 1.0, params: {deadband: 0.05, max_jerk: 0.5}}
  - {term: oscillation_rate, weight: 0.5, params: {max_oscillation: 1.0, curve_weight: 1.5}}
  - {term: curvature_consistency, weight: 0.5, params: {gain: 2.0, sharp_curvature: 0.03}}
  - {term: counter_steer, weight: 0.5, params: {threshold_deg: 10.0}}
  - {term: heading_alignment_curve_weighted, weight: 0.1, params: {curve_weight: 2.0}}
  - {term: survival_gated, weight: 1.0, params: {bonus: 0.05, max_lane: 0.35, max_heading: 0.3}}
  - {term: progress_gated, weight: 1.0, params: {per_m: 1.0, k: 2.0}}
  - {term: terminal_failure, weight: 1.0, params: {collision: 10.0, off_road: 10.0}}
provenance: {source: llm, model: gpt-5.2, reviewed: human}
