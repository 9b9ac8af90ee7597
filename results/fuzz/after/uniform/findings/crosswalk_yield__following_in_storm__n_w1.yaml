# asildrive fuzz finding: crosswalk_yield on template following_in_storm at junction n_w1
# found by episode s0291 of `fuzz --search uniform --seed 0`; shrunk in 24 episode(s)
# changed from the template: seed, ego.speed_kmh, hazard.gap_m, traffic.vehicles, traffic.pedestrians, traffic.cyclists
# reproduce (in the fuzz folder): asildrive run --scenario findings/crosswalk_yield__following_in_storm__n_w1.yaml --seed 3527 --out runs/crosswalk_yield__following_in_storm__n_w1
name: following_in_storm
description: 'fuzz finding: crosswalk_yield at junction n_w1 (following_in_storm, shrunk)'
weather: MidRainyNoon
storm:
  to: HardRainNoon
  start_s: 0.0
  duration_s: 20.0
traffic:
  vehicles: 2
  pedestrians: 48
  cyclists: 1
  parked: 2
ego:
  speed_kmh: 19.83
steps: 500
hazard:
  kind: close_lead
  gap_m: 4.65
category: adverse_weather
