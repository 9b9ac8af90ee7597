"""Baseline drivers: published driving policies reimplemented on the Driver protocol."""
