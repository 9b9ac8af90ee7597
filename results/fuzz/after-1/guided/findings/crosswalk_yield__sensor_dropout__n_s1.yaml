# asildrive fuzz finding: crosswalk_yield on template sensor_dropout at junction n_s1
# found by episode s0445 of `fuzz --search guided --seed 0`; shrunk in 24 episode(s)
# changed from the template: seed, ego.speed_kmh, hazard.lead_gap_m, hazard.duration_s, weather, fault0.kind, fault0.start_s, fault0.duration_s, fault1.start_s
# reproduce (in the fuzz folder): asildrive run --scenario findings/crosswalk_yield__sensor_dropout__n_s1.yaml --seed 748 --out runs/crosswalk_yield__sensor_dropout__n_s1
name: sensor_dropout
description: 'fuzz finding: crosswalk_yield at junction n_s1 (sensor_dropout, shrunk)'
weather: CloudySunset
traffic:
  vehicles: 15
  pedestrians: 15
  cyclists: 2
  parked: 4
ego:
  speed_kmh: 32.16
steps: 400
hazard:
  kind: sensor_fault
  lead_gap_m: 31.36
  duration_s: 7.61
faults:
- fault: lidar_frozen
  start_s: 4.13
  duration_s: 0.86
- fault: lidar_dropout
  start_s: 8.47
  duration_s: 5
- fault: delayed_data
  start_s: 2
  duration_s: 5
category: sensor_degradation
