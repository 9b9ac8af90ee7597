# Paper, figure 6(b): stop at a red traffic light in heavy rain.
- timestamp_s: 0.0
  ego_speed_kmh: 20.0
  traffic_light: {state: red, distance_m: 7.0}
  intersection: {approaching: true, distance_m: 7.0, control: traffic_light}
  environment: {weather_preset: HardRainNoon, precipitation: 85, wetness: 100, cloudiness: 90,
                sun_altitude_deg: 45}
  road: {scenario: adverse_weather}
