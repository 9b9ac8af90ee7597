"""Sensor-mode perception: camera lanes and markings, detector, light colour, LiDAR, fusion."""
