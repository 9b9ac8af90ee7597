# V2, after the critique of V1 (paper, Appendix B): Huber-capped penalties (max_lane 2.0,
# max_jerk 0.5, max_oscillation 1.0), oscillation as a bounded rate in [0, 1], curvature-adaptive
# lookahead (6 m sharp / 12 m gentle), a curve-survival bonus; weights 0.60 / 0.25 / 0.90 /
# 1.00 / 0.80.
version: v2
parent: v1
description: Capped penalties, bounded oscillation rate, adaptive lookahead, curve survival bonus.
groups: {lane_keeping: 0.60, smoothness: 0.25, curve_tracking: 0.90, safety: 1.00, progress: 0.80}
terms:
  - {term: lane_huber_capped, weight: 1.0, params: {max_lane: 2.0, delta: 0.5}}
  - {term: jerk_capped, weight: 1.0, params: {max_jerk: 0.5}}
  - {term: oscillation_rate, weight: 1.0, params: {max_oscillation: 1.0, curve_weight: 1.5}}
  - {term: anticipation_adaptive, weight: 0.2, params: {sharp_curvature: 0.03}}
  - {term: curve_survival, weight: 1.0, params: {bonus: 0.05}}
  - {term: progress, weight: 1.0, params: {per_m: 1.0}}
  - {term: terminal_failure, weight: 1.0, params: {collision: 10.0, off_road: 10.0}}
provenance: {source: llm, model: gpt-5.2, reviewed: human}
