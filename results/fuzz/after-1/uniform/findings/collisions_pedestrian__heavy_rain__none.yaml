# asildrive fuzz finding: collisions_pedestrian on template heavy_rain at junction none
# found by episode s0443 of `fuzz --search uniform --seed 0`; shrunk in 24 episode(s)
# changed from the template: seed, ego.speed_kmh, weather, traffic.vehicles, traffic.pedestrians, traffic.cyclists, traffic.parked, fault1.kind, fault1.start_s, fault1.duration_s
# reproduce (in the fuzz folder): asildrive run --scenario findings/collisions_pedestrian__heavy_rain__none.yaml --seed 8546 --out runs/collisions_pedestrian__heavy_rain__none
name: heavy_rain
description: 'fuzz finding: collisions_pedestrian at junction none (heavy_rain, shrunk)'
weather: CloudySunset
traffic:
  vehicles: 2
  pedestrians: 64
  cyclists: 10
  parked: 11
ego:
  speed_kmh: 44.51
steps: 600
faults:
- fault: camera_frozen
  start_s: 11.01
  duration_s: 5.86
category: adverse_weather
