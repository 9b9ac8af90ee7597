# asildrive fuzz finding: stop_infraction on template following_in_storm at junction n_m2
# found by episode s0175 of `fuzz --search guided --seed 0`; shrunk in 24 episode(s)
# changed from the template: seed, hazard.gap_m
# reproduce (in the fuzz folder): asildrive run --scenario findings/stop_infraction__following_in_storm__n_m2.yaml --seed 5674 --out runs/stop_infraction__following_in_storm__n_m2
name: following_in_storm
description: 'fuzz finding: stop_infraction at junction n_m2 (following_in_storm, shrunk)'
weather: MidRainyNoon
storm:
  to: HardRainNoon
  start_s: 0.0
  duration_s: 20.0
traffic:
  vehicles: 15
  pedestrians: 10
  cyclists: 0
  parked: 2
ego:
  speed_kmh: 25
steps: 500
hazard:
  kind: close_lead
  gap_m: 6.36
category: adverse_weather
