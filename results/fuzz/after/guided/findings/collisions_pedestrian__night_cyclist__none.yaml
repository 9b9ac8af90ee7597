# asildrive fuzz finding: collisions_pedestrian on template night_cyclist at junction none
# found by episode s0329 of `fuzz --search guided --seed 0`; shrunk in 24 episode(s)
# changed from the template: seed, ego.speed_kmh, hazard.gap_m, hazard.speed_mps, fault1.kind, fault1.start_s, fault1.duration_s
# reproduce (in the fuzz folder): asildrive run --scenario findings/collisions_pedestrian__night_cyclist__none.yaml --seed 2465 --out runs/collisions_pedestrian__night_cyclist__none
name: night_cyclist
description: 'fuzz finding: collisions_pedestrian at junction none (night_cyclist, shrunk)'
weather: ClearNight
traffic:
  vehicles: 10
  pedestrians: 10
  cyclists: 0
  parked: 2
ego:
  speed_kmh: 20.99
steps: 500
hazard:
  kind: cyclist_ahead
  gap_m: 50
  speed_mps: 5.5
faults:
- fault: camera_frozen
  start_s: 16.57
  duration_s: 4.36
category: vulnerable_road_users
