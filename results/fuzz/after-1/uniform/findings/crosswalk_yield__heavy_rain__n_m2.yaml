# asildrive fuzz finding: crosswalk_yield on template heavy_rain at junction n_m2
# found by episode s0077 of `fuzz --search uniform --seed 0`; shrunk in 24 episode(s)
# changed from the template: seed, ego.speed_kmh, weather, traffic.vehicles, traffic.pedestrians, traffic.cyclists, traffic.parked, fault1.kind, fault1.start_s, fault1.duration_s
# reproduce (in the fuzz folder): asildrive run --scenario findings/crosswalk_yield__heavy_rain__n_m2.yaml --seed 7500 --out runs/crosswalk_yield__heavy_rain__n_m2
name: heavy_rain
description: 'fuzz finding: crosswalk_yield at junction n_m2 (heavy_rain, shrunk)'
weather: WetSunset
traffic:
  vehicles: 27
  pedestrians: 73
  cyclists: 1
  parked: 6
ego:
  speed_kmh: 10.54
steps: 600
faults:
- fault: camera_frozen
  start_s: 11.49
  duration_s: 8.33
category: adverse_weather
