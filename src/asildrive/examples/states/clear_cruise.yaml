# Nominal: clear noon, empty road; no rule should fire.
- timestamp_s: 0.0
  ego_speed_kmh: 29.0
