# V2, after the critique of V1 (paper, Appendix B): V1's terms with every penalty capped by the
# Huber loss (delta = max_lane 2.0, max_jerk 0.5, max_oscillation 1.0: quadratic inside,
# linear beyond, so no penalty's slope exceeds its max), the oscillation a bounded rate in
# [0, 1] instead of a count, a curvature-adaptive lookahead (6 m in sharp bends, 12 m in gentle
# ones), a curve-survival bonus for keeping progress through curves; weights 0.60 / 0.25 /
# 0.90 / 1.00 / 0.80.
version: v2
parent: v1
description: Huber-capped penalties, bounded oscillation rate, adaptive lookahead, curve survival bonus.
groups: {lane_keeping: 0.60, smoothness: 0.25, curve_tracking: 0.90, safety: 1.00, progress: 0.80}
terms:
  - {term: lane_huber_capped, weight: 1.0, origin: paper, params: {max_lane: 2.0}}
  - {term: steer_change, weight: 1.0, origin: paper}
  # the rate over the last 20 steps (1 s); curve_weight 1.5 keeps V1's stronger curve weighting (ours)
  - {term: oscillation_rate, weight: 1.0, origin: paper, params: {max_oscillation: 1.0, curve_weight: 1.5}}
  - {term: jerk_capped, weight: 1.0, origin: paper, params: {max_jerk: 0.5}}
  # sharp: |curvature| >= 0.03 1/m, a radius under 33 m (ours: the paper names no threshold)
  - {term: anticipation_adaptive, weight: 1.0, origin: paper, params: {sharp_curvature: 0.03}}
  # 0.05 a curve step that moves >= 0.05 m (1 m/s), about a fifth of a step's progress reward
  # at 20 km/h (ours: the paper gives no size)
  - {term: curve_survival, weight: 1.0, origin: paper, params: {bonus: 0.05, min_progress_m: 0.05}}
  - {term: progress, weight: 1.0, origin: paper, params: {per_m: 1.0}}
  - {term: terminal_failure, weight: 1.0, origin: paper, params: {collision: 100.0, off_road: 100.0}}
provenance: {source: llm, model: gpt-5.2, reviewed: human}
