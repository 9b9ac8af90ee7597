name: heavy_rain
description: Hard rain at noon (rule 53 - substantial speed reduction in heavy rain).
weather: HardRainNoon
traffic: {vehicles: 20, pedestrians: 20, cyclists: 2, parked: 4}
ego: {speed_kmh: 20}
steps: 600
category: adverse_weather
