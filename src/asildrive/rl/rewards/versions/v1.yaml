# V1, after GPT-5.2's critique of V0 (paper, Appendix B): curve-weighted oscillation penalty,
# jerk penalty on the second difference of steer, quadratic lane penalty, far-waypoint
# anticipation at 12 m; the LLM's weights 0.75 / 0.80 / 0.85 / 1.00 / 0.25.
version: v1
parent: v0
description: Curve-weighted oscillation, steering jerk, quadratic lane penalty, 12 m anticipation.
groups: {lane_keeping: 0.75, smoothness: 0.80, curve_tracking: 0.85, safety: 1.00, progress: 0.25}
terms:
  - {term: lane_quadratic, weight: 1.0}
  - {term: oscillation_curve_weighted, weight: 1.0, params: {curve_weight: 2.0}}
  - {term: jerk, weight: 1.0}
  - {term: anticipation, weight: 0.2, params: {lookahead_m: 12.0}}
  - {term: progress, weight: 1.0, params: {per_m: 1.0}}
  - {term: terminal_failure, weight: 1.0, params: {collision: 10.0, off_road: 10.0}}
provenance: {source: llm, model: gpt-5.2, reviewed: human}
