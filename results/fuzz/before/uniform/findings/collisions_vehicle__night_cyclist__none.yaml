# asildrive fuzz finding: collisions_vehicle on template night_cyclist at junction none
# found by episode s0282 of `fuzz --search uniform --seed 0`; shrunk in 22 episode(s)
# changed from the template: ego.speed_kmh, hazard.gap_m, hazard.speed_mps
# reproduce: asildrive run --scenario collisions_vehicle__night_cyclist__none.yaml --seed 0 --out runs/collisions_vehicle__night_cyclist__none
name: night_cyclist
description: 'fuzz finding: collisions_vehicle at junction none (night_cyclist, shrunk)'
weather: ClearNight
traffic:
  vehicles: 10
  pedestrians: 10
  cyclists: 0
  parked: 2
ego:
  speed_kmh: 42.41
steps: 500
hazard:
  kind: cyclist_ahead
  gap_m: 8.97
  speed_mps: 2.96
category: vulnerable_road_users
