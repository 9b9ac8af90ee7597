"""The route benchmark: drivers on routes, scored with the CARLA Leaderboard's metrics."""
