# asildrive fuzz finding: stop_infraction on template heavy_rain at junction n_m2
# found by episode s0055 of `fuzz --search guided --seed 0`; shrunk in 15 episode(s)
# changed from the template: seed
# reproduce (in the fuzz folder): asildrive run --scenario findings/stop_infraction__heavy_rain__n_m2.yaml --seed 4761 --out runs/stop_infraction__heavy_rain__n_m2
name: heavy_rain
description: 'fuzz finding: stop_infraction at junction n_m2 (heavy_rain, shrunk)'
weather: HardRainNoon
traffic:
  vehicles: 20
  pedestrians: 20
  cyclists: 2
  parked: 4
ego:
  speed_kmh: 20
steps: 600
category: adverse_weather
