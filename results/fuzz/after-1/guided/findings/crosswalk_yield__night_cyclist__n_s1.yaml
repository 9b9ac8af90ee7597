# asildrive fuzz finding: crosswalk_yield on template night_cyclist at junction n_s1
# found by episode s0308 of `fuzz --search guided --seed 0`; shrunk in 24 episode(s)
# changed from the template: seed, ego.speed_kmh, weather, traffic.vehicles
# reproduce (in the fuzz folder): asildrive run --scenario findings/crosswalk_yield__night_cyclist__n_s1.yaml --seed 3808 --out runs/crosswalk_yield__night_cyclist__n_s1
name: night_cyclist
description: 'fuzz finding: crosswalk_yield at junction n_s1 (night_cyclist, shrunk)'
weather: ClearNoon
traffic:
  vehicles: 60
  pedestrians: 10
  cyclists: 0
  parked: 2
ego:
  speed_kmh: 2.53
steps: 500
hazard:
  kind: cyclist_ahead
  gap_m: 25
  speed_mps: 4
category: vulnerable_road_users
