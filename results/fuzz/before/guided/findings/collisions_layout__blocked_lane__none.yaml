# asildrive fuzz finding: collisions_layout on template blocked_lane at junction none
# found by episode s0238 of `fuzz --search guided --seed 0`; shrunk in 16 episode(s)
# changed from the template: seed, ego.speed_kmh, hazard.gap_m, weather
# reproduce (in the fuzz folder): asildrive run --scenario findings/collisions_layout__blocked_lane__none.yaml --seed 2832 --out runs/collisions_layout__blocked_lane__none
name: blocked_lane
description: 'fuzz finding: collisions_layout at junction none (blocked_lane, shrunk)'
weather: WetCloudyNight
traffic:
  vehicles: 10
  pedestrians: 15
  cyclists: 0
  parked: 2
ego:
  speed_kmh: 48.57
steps: 400
hazard:
  kind: blocked_lane
  gap_m: 18.12
  duration_s: 10000
category: nominal
