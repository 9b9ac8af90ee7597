# V0, the baseline trained without LLM feedback (paper, Appendix B and Sec. 3.4: "the reward
# signal penalises lane deviation and steering discontinuities"), with the progress and safety
# the outcomes name (off_road, collision, good_progress, completed).
# Every term's `origin`: `paper` where Appendix B names it (progress and safety: its groups),
# `ours` for a term it does not name; a value the paper does not give says "(ours)" and why.
version: v0
parent: null
description: Baseline - linear lane penalty, steering discontinuity, progress, safety.
# the paper gives V0 no group weights (its LLM proposed the first ones for V1): all 1
groups: {lane_keeping: 1.00, smoothness: 1.00, curve_tracking: 1.00, safety: 1.00, progress: 1.00}
terms:
  - {term: lane_linear, weight: 1.0, origin: paper}
  - {term: steer_change, weight: 1.0, origin: paper}
  # per_m: 1 per path metre (ours: the paper gives no scale)
  - {term: progress, weight: 1.0, origin: paper, params: {per_m: 1.0}}
  # 100 per failure (ours: the paper gives no size): worth 30-100 curve steps of noisy
  # steering's penalties, so leaving the road early does not pay (-10 was worth 6-13)
  - {term: terminal_failure, weight: 1.0, origin: paper, params: {collision: 100.0, off_road: 100.0}}
provenance: {source: human, model: "", reviewed: human}
