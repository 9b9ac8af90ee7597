"""Sensors of the embedded world: a forward camera and a LiDAR rendered from the SUMO scene."""
