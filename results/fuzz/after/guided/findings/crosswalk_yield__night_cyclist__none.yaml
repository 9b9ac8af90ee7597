# asildrive fuzz finding: crosswalk_yield on template night_cyclist at junction none
# found by episode s0077 of `fuzz --search guided --seed 0`; shrunk in 24 episode(s)
# changed from the template: seed, ego.speed_kmh, traffic.pedestrians
# reproduce (in the fuzz folder): asildrive run --scenario findings/crosswalk_yield__night_cyclist__none.yaml --seed 9166 --out runs/crosswalk_yield__night_cyclist__none
name: night_cyclist
description: 'fuzz finding: crosswalk_yield at junction none (night_cyclist, shrunk)'
weather: ClearNight
traffic:
  vehicles: 10
  pedestrians: 39
  cyclists: 0
  parked: 2
ego:
  speed_kmh: 5.31
steps: 500
hazard:
  kind: cyclist_ahead
  gap_m: 25
  speed_mps: 4
category: vulnerable_road_users
