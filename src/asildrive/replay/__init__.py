"""Replay: bird's-eye frames of a recorded episode with the decision overlay (reads the trace)."""
