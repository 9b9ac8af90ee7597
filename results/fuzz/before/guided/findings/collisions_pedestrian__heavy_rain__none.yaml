# asildrive fuzz finding: collisions_pedestrian on template heavy_rain at junction none
# found by episode s0190 of `fuzz --search guided --seed 0`; shrunk in 24 episode(s)
# changed from the template: seed, ego.speed_kmh, traffic.vehicles, traffic.pedestrians
# reproduce (in the fuzz folder): asildrive run --scenario findings/collisions_pedestrian__heavy_rain__none.yaml --seed 5718 --out runs/collisions_pedestrian__heavy_rain__none
name: heavy_rain
description: 'fuzz finding: collisions_pedestrian at junction none (heavy_rain, shrunk)'
weather: HardRainNoon
traffic:
  vehicles: 48
  pedestrians: 45
  cyclists: 2
  parked: 4
ego:
  speed_kmh: 12.83
steps: 600
category: adverse_weather
