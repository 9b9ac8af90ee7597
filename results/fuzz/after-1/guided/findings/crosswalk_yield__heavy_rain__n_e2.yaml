# asildrive fuzz finding: crosswalk_yield on template heavy_rain at junction n_e2
# found by episode s0433 of `fuzz --search guided --seed 0`; shrunk in 24 episode(s)
# changed from the template: seed, ego.speed_kmh, weather, traffic.vehicles, traffic.pedestrians, traffic.cyclists, traffic.parked, fault0.kind, fault0.start_s, fault0.duration_s
# reproduce (in the fuzz folder): asildrive run --scenario findings/crosswalk_yield__heavy_rain__n_e2.yaml --seed 8402 --out runs/crosswalk_yield__heavy_rain__n_e2
name: heavy_rain
description: 'fuzz finding: crosswalk_yield at junction n_e2 (heavy_rain, shrunk)'
weather: HardRainSunset
traffic:
  vehicles: 12
  pedestrians: 74
  cyclists: 9
  parked: 12
ego:
  speed_kmh: 0.53
steps: 600
faults:
- fault: lidar_dropout
  start_s: 7.56
  duration_s: 8.57
category: adverse_weather
