"""Reward terms (code) and reward versions (data: ``versions/v0.yaml`` ... ``v3.yaml``)."""
