# Paper, figure 3(a): rule 53, substantial speed reduction in heavy rain.
- timestamp_s: 0.0
  ego_speed_kmh: 28.0
  environment: {weather_preset: HardRainNoon, precipitation: 90, wetness: 100, cloudiness: 90,
                fog_density: 10, sun_altitude_deg: 45}
  visibility: {range_m: 60}
  road: {scenario: adverse_weather}
- timestamp_s: 0.05
  ego_speed_kmh: 28.0
  environment: {weather_preset: HardRainNoon, precipitation: 90, wetness: 100, cloudiness: 90,
                fog_density: 10, sun_altitude_deg: 45}
  visibility: {range_m: 60}
  road: {scenario: adverse_weather}
