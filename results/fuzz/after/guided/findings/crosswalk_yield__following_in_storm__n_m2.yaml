# asildrive fuzz finding: crosswalk_yield on template following_in_storm at junction n_m2
# found by episode s0175 of `fuzz --search guided --seed 0`; shrunk in 24 episode(s)
# changed from the template: seed, ego.speed_kmh, hazard.gap_m, weather, traffic.vehicles, traffic.pedestrians
# reproduce (in the fuzz folder): asildrive run --scenario findings/crosswalk_yield__following_in_storm__n_m2.yaml --seed 5674 --out runs/crosswalk_yield__following_in_storm__n_m2
name: following_in_storm
description: 'fuzz finding: crosswalk_yield at junction n_m2 (following_in_storm, shrunk)'
weather: WetCloudyNoon
storm:
  to: HardRainNoon
  start_s: 0.0
  duration_s: 20.0
traffic:
  vehicles: 4
  pedestrians: 67
  cyclists: 0
  parked: 2
ego:
  speed_kmh: 25.18
steps: 500
hazard:
  kind: close_lead
  gap_m: 6.36
category: adverse_weather
