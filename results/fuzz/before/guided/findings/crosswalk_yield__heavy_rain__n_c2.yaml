# asildrive fuzz finding: crosswalk_yield on template heavy_rain at junction n_c2
# found by episode s0359 of `fuzz --search guided --seed 0`; shrunk in 24 episode(s)
# changed from the template: seed, ego.speed_kmh, weather, traffic.vehicles, traffic.pedestrians, traffic.cyclists, traffic.parked, fault0.kind, fault0.start_s, fault0.duration_s
# reproduce (in the fuzz folder): asildrive run --scenario findings/crosswalk_yield__heavy_rain__n_c2.yaml --seed 3479 --out runs/crosswalk_yield__heavy_rain__n_c2
name: heavy_rain
description: 'fuzz finding: crosswalk_yield at junction n_c2 (heavy_rain, shrunk)'
weather: SoftRainNoon
traffic:
  vehicles: 57
  pedestrians: 37
  cyclists: 4
  parked: 10
ego:
  speed_kmh: 6.07
steps: 600
faults:
- fault: camera_dropout
  start_s: 7.49
  duration_s: 3.9
category: adverse_weather
