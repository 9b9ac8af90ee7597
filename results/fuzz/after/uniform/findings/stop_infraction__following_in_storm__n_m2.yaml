# asildrive fuzz finding: stop_infraction on template following_in_storm at junction n_m2
# found by episode s0210 of `fuzz --search uniform --seed 0`; shrunk in 24 episode(s)
# changed from the template: seed, ego.speed_kmh, hazard.gap_m, traffic.vehicles, traffic.pedestrians, traffic.cyclists
# reproduce (in the fuzz folder): asildrive run --scenario findings/stop_infraction__following_in_storm__n_m2.yaml --seed 2978 --out runs/stop_infraction__following_in_storm__n_m2
name: following_in_storm
description: 'fuzz finding: stop_infraction at junction n_m2 (following_in_storm, shrunk)'
weather: MidRainyNoon
storm:
  to: HardRainNoon
  start_s: 0.0
  duration_s: 20.0
traffic:
  vehicles: 12
  pedestrians: 22
  cyclists: 7
  parked: 2
ego:
  speed_kmh: 22.71
steps: 500
hazard:
  kind: close_lead
  gap_m: 6.48
category: adverse_weather
