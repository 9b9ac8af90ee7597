# V0, the baseline trained without LLM feedback (paper, Appendix B): lane deviation and
# steering-discontinuity penalties, progress, safety. The paper gives no V0 group weights; all 1.
version: v0
parent: null
description: Baseline - linear lane penalty, steering discontinuity, progress, safety.
groups: {lane_keeping: 1.00, smoothness: 1.00, curve_tracking: 1.00, safety: 1.00, progress: 1.00}
terms:
  - {term: lane_linear, weight: 1.0}
  - {term: steer_change, weight: 1.0}
  - {term: progress, weight: 1.0, params: {per_m: 1.0}}
  - {term: terminal_failure, weight: 1.0, params: {collision: 10.0, off_road: 10.0}}
provenance: {source: human, model: "", reviewed: human}
