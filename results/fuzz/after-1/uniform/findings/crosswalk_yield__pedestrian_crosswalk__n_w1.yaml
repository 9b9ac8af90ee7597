# asildrive fuzz finding: crosswalk_yield on template pedestrian_crosswalk at junction n_w1
# found by episode s0149 of `fuzz --search uniform --seed 0`; shrunk in 24 episode(s)
# changed from the template: seed, ego.speed_kmh, hazard.trigger_m, traffic.cyclists, fault0.start_s, fault0.duration_s, fault1.kind, fault1.start_s, fault1.duration_s
# reproduce (in the fuzz folder): asildrive run --scenario findings/crosswalk_yield__pedestrian_crosswalk__n_w1.yaml --seed 9469 --out runs/crosswalk_yield__pedestrian_crosswalk__n_w1
name: pedestrian_crosswalk
description: 'fuzz finding: crosswalk_yield at junction n_w1 (pedestrian_crosswalk, shrunk)'
weather: ClearNoon
traffic:
  vehicles: 10
  pedestrians: 10
  cyclists: 7
  parked: 2
ego:
  speed_kmh: 28.41
steps: 400
hazard:
  kind: pedestrian_crossing
  trigger_m: 17.67
faults:
- fault: camera_frozen
  start_s: 10.37
  duration_s: 9.89
category: vulnerable_road_users
