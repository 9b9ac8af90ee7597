# asildrive fuzz finding: collisions_layout on template blocked_lane at junction n_e2
# found by episode s0042 of `fuzz --search uniform --seed 0`; shrunk in 22 episode(s)
# changed from the template: seed, ego.speed_kmh, hazard.gap_m
# reproduce: asildrive run --scenario collisions_layout__blocked_lane__n_e2.yaml --seed 4737 --out runs/collisions_layout__blocked_lane__n_e2
name: blocked_lane
description: 'fuzz finding: collisions_layout at junction n_e2 (blocked_lane, shrunk)'
weather: WetSunset
traffic:
  vehicles: 10
  pedestrians: 15
  cyclists: 0
  parked: 2
ego:
  speed_kmh: 49.94
steps: 400
hazard:
  kind: blocked_lane
  gap_m: 16.22
  duration_s: 10000
category: nominal
