# V1, after GPT-5.2's critique of V0 (paper, Appendix B): V0's terms, with an oscillation
# penalty weighted up in curves, a steering jerk penalty on the second difference of the steer,
# the lane penalty quadratic instead of linear, and a curve-anticipation reward at a 12 m far
# waypoint; the LLM's weights 0.75 / 0.80 / 0.85 / 1.00 / 0.25. Nothing of V0 is removed.
version: v1
parent: v0
description: Curve-weighted oscillation, steering jerk, quadratic lane penalty, 12 m anticipation.
groups: {lane_keeping: 0.75, smoothness: 0.80, curve_tracking: 0.85, safety: 1.00, progress: 0.25}
terms:
  - {term: lane_quadratic, weight: 1.0, origin: paper}
  - {term: steer_change, weight: 1.0, origin: paper}
  # curve_weight 2: "stronger weighting during curves" (the factor is ours)
  - {term: oscillation_curve_weighted, weight: 1.0, origin: paper, params: {curve_weight: 2.0}}
  - {term: jerk, weight: 1.0, origin: paper}
  # cos(angle) - 1 to the 12 m waypoint: 0 pointing at it (the shape is ours: no constant part)
  - {term: anticipation, weight: 1.0, origin: paper, params: {lookahead_m: 12.0}}
  - {term: progress, weight: 1.0, origin: paper, params: {per_m: 1.0}}
  - {term: terminal_failure, weight: 1.0, origin: paper, params: {collision: 100.0, off_road: 100.0}}
provenance: {source: llm, model: gpt-5.2, reviewed: human}
