# Paper, figure 6(a): short following distance (rule 156) with an approaching storm (rule 93).
- timestamp_s: 0.0
  ego_speed_kmh: 30.0
  objects:
    - {kind: vehicle, confidence: 0.93, distance_m: 11.0, closing_speed_mps: 0.5, bearing_deg: 0,
       lane: ego_lane, speed_mps: 7.8}
  front_distance_m: 11.0
  environment: {weather_preset: MidRainyNoon, precipitation: 45, wetness: 50, cloudiness: 95,
                sun_altitude_deg: 40, trend: worsening}
  road: {scenario: adverse_weather}
