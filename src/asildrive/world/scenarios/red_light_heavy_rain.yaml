name: red_light_heavy_rain
description: The light ahead turns red as the ego approaches in hard rain; it must stop before the line.
weather: HardRainNoon
traffic: {vehicles: 10, pedestrians: 10, cyclists: 0, parked: 2}
ego: {speed_kmh: 25}
steps: 400
hazard: {kind: red_light, trigger_m: 60}
category: adverse_weather
