# asildrive fuzz finding: crosswalk_yield on template pedestrian_crosswalk at junction none
# found by episode s0360 of `fuzz --search guided --seed 0`; shrunk in 24 episode(s)
# changed from the template: seed, ego.speed_kmh, hazard.trigger_m, weather, fault0.kind, fault0.start_s, fault0.duration_s
# reproduce (in the fuzz folder): asildrive run --scenario findings/crosswalk_yield__pedestrian_crosswalk__none.yaml --seed 8675 --out runs/crosswalk_yield__pedestrian_crosswalk__none
name: pedestrian_crosswalk
description: 'fuzz finding: crosswalk_yield at junction none (pedestrian_crosswalk, shrunk)'
weather: HardRainNoon
traffic:
  vehicles: 10
  pedestrians: 10
  cyclists: 0
  parked: 2
ego:
  speed_kmh: 6.66
steps: 400
hazard:
  kind: pedestrian_crossing
  trigger_m: 5
faults:
- fault: camera_dropout
  start_s: 12.53
  duration_s: 4.42
category: vulnerable_road_users
