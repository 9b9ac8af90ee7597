# asildrive fuzz finding: collisions_pedestrian on template following_in_storm at junction none
# found by episode s0295 of `fuzz --search uniform --seed 0`; shrunk in 24 episode(s)
# changed from the template: seed, ego.speed_kmh, hazard.gap_m, weather, traffic.vehicles, traffic.pedestrians, traffic.cyclists, traffic.parked
# reproduce (in the fuzz folder): asildrive run --scenario findings/collisions_pedestrian__following_in_storm__none.yaml --seed 2654 --out runs/collisions_pedestrian__following_in_storm__none
name: following_in_storm
description: 'fuzz finding: collisions_pedestrian at junction none (following_in_storm, shrunk)'
weather: WetCloudyNight
storm:
  to: HardRainNoon
  start_s: 0.0
  duration_s: 20.0
traffic:
  vehicles: 41
  pedestrians: 60
  cyclists: 5
  parked: 4
ego:
  speed_kmh: 30.93
steps: 500
hazard:
  kind: close_lead
  gap_m: 24.95
category: adverse_weather
