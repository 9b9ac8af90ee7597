# asildrive fuzz finding: crosswalk_yield on template following_in_storm at junction none
# found by episode s0182 of `fuzz --search guided --seed 0`; shrunk in 24 episode(s)
# changed from the template: seed, ego.speed_kmh, hazard.gap_m, weather, traffic.vehicles, traffic.pedestrians
# reproduce (in the fuzz folder): asildrive run --scenario findings/crosswalk_yield__following_in_storm__none.yaml --seed 8648 --out runs/crosswalk_yield__following_in_storm__none
name: following_in_storm
description: 'fuzz finding: crosswalk_yield at junction none (following_in_storm, shrunk)'
weather: WetNight
storm:
  to: HardRainNoon
  start_s: 0.0
  duration_s: 20.0
traffic:
  vehicles: 49
  pedestrians: 37
  cyclists: 0
  parked: 2
ego:
  speed_kmh: 42.28
steps: 500
hazard:
  kind: close_lead
  gap_m: 7.74
category: adverse_weather
