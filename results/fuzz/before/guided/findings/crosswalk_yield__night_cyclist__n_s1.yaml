# asildrive fuzz finding: crosswalk_yield on template night_cyclist at junction n_s1
# found by episode s0243 of `fuzz --search guided --seed 0`; shrunk in 24 episode(s)
# changed from the template: seed, ego.speed_kmh, hazard.gap_m, hazard.speed_mps, weather, traffic.vehicles, traffic.pedestrians, traffic.cyclists, traffic.parked, fault0.kind, fault0.start_s, fault0.duration_s
# reproduce (in the fuzz folder): asildrive run --scenario findings/crosswalk_yield__night_cyclist__n_s1.yaml --seed 9932 --out runs/crosswalk_yield__night_cyclist__n_s1
name: night_cyclist
description: 'fuzz finding: crosswalk_yield at junction n_s1 (night_cyclist, shrunk)'
weather: WetCloudyNoon
traffic:
  vehicles: 21
  pedestrians: 63
  cyclists: 1
  parked: 7
ego:
  speed_kmh: 18.86
steps: 500
hazard:
  kind: cyclist_ahead
  gap_m: 38.87
  speed_mps: 4.69
faults:
- fault: camera_dropout
  start_s: 2.08
  duration_s: 7.89
category: vulnerable_road_users
