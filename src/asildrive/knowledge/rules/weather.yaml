# Weather rules (ids 52-69 and 90-99): rain, wet roads, fog, visibility, sun glare and storms
# rolling in. Generated offline by the LLM, mapped to executable conditions/actions and reviewed
# by a human. precipitation, fog_density, wetness and cloudiness are 0..100 as CARLA's
# WeatherParameters; graded factors combine through the engine's tightest speed envelope.

rules:
  - id: 52
    name: light_rain_slow
    category: weather
    condition: "precipitation >= 20"
    action: {type: speed_factor, factor: 0.85}
    severity: low
    rationale: Even light rain lengthens braking distances and reduces visibility.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {precipitation: 30, ego_speed_kmh: 30}
      quiet:
        - {precipitation: 15, ego_speed_kmh: 30}

  - id: 53
    name: heavy_rain_substantial_slowdown
    category: weather
    condition: "precipitation >= 60"
    action: {type: speed_factor, factor: 0.5}
    severity: high
    rationale: Heavy rain sharply reduces grip and visibility and risks aquaplaning, so a substantial speed reduction is required.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {precipitation: 80, ego_speed_kmh: 30}
      quiet:
        - {precipitation: 55, ego_speed_kmh: 30}

  - id: 55
    name: moderate_rain_slow
    category: weather
    condition: "precipitation >= 40"
    action: {type: speed_factor, factor: 0.7}
    severity: medium
    rationale: Moderate rain reduces tyre grip and the camera's view of the road.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {precipitation: 45, ego_speed_kmh: 30}
      quiet:
        - {precipitation: 35, ego_speed_kmh: 30}

  - id: 56
    name: wet_road_slow
    category: weather
    condition: "wetness >= 50"
    action: {type: speed_factor, factor: 0.85}
    severity: low
    rationale: A wet road surface lengthens the stopping distance even after the rain has stopped.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {wetness: 60, ego_speed_kmh: 30}
      quiet:
        - {wetness: 45, ego_speed_kmh: 30}

  - id: 57
    name: wet_road_curve_slow
    category: weather
    condition: "is_curve and (wetness >= 40 or precipitation >= 40)"
    action: {type: speed_factor, factor: 0.6}
    severity: medium
    rationale: Lateral grip in a bend is much lower on a wet road.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {is_curve: true, curvature_1pm: 0.03, wetness: 50}
      quiet:
        - {is_curve: false, wetness: 50}
        - {is_curve: true, curvature_1pm: 0.03, wetness: 35, precipitation: 35}

  - id: 58
    name: wet_sharp_bend_slow
    category: weather
    condition: "abs(curvature_1pm) > 0.03 and wetness >= 60"
    action: {type: speed_factor, factor: 0.45}
    severity: high
    rationale: A sharp bend on a very wet road can make the tyres lose grip at normal speed.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {is_curve: true, curvature_1pm: -0.05, wetness: 70}
      quiet:
        - {is_curve: true, curvature_1pm: 0.025, wetness: 70}

  - id: 60
    name: light_fog_slow
    category: weather
    condition: "fog_density_near >= 25"
    action: {type: speed_factor, factor: 0.8}
    severity: low
    rationale: Light fog reduces contrast, so other road users are recognised later.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: the fog within 50 m of the car (fog_density_near), not fog that starts beyond it (ClearNight and WetNight: from 75 m)'}
    examples:
      fires:
        - {fog_density_near: 30}
      quiet:
        - {fog_density_near: 20}

  - id: 61
    name: fog_slow
    category: weather
    condition: "fog_density_near >= 50"
    action: {type: speed_factor, factor: 0.6}
    severity: medium
    rationale: In fog the vehicle must be able to stop within the distance it can see.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: the fog within 50 m of the car (fog_density_near), not fog that starts beyond it (ClearNight and WetNight: from 75 m)'}
    examples:
      fires:
        - {fog_density_near: 60}
      quiet:
        - {fog_density_near: 45}

  - id: 62
    name: dense_fog_slow
    category: weather
    condition: "fog_density_near >= 75"
    action: {type: speed_factor, factor: 0.4}
    severity: high
    rationale: Dense fog leaves only a few metres of sight, so drive very slowly.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: the fog within 50 m of the car (fog_density_near), not fog that starts beyond it (ClearNight and WetNight: from 75 m)'}
    examples:
      fires:
        - {fog_density_near: 90}
      quiet:
        - {fog_density_near: 70}

  - id: 64
    name: reduced_visibility_slow
    category: weather
    condition: "visibility_m < 60"
    action: {type: speed_factor, factor: 0.7}
    severity: medium
    rationale: Speed must allow stopping within the visible distance.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {visibility_m: 50}
      quiet:
        - {visibility_m: 65}

  - id: 65
    name: poor_visibility_slow
    category: weather
    condition: "visibility_m < 30"
    action: {type: speed_factor, factor: 0.45}
    severity: high
    rationale: With under 30 m of visibility hazards appear with little warning.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {visibility_m: 20}
      quiet:
        - {visibility_m: 35}

  - id: 66
    name: near_zero_visibility_crawl
    category: weather
    condition: "visibility_m < 15"
    action: {type: speed_cap, kmh: 8.0, mode: defensive}
    severity: high
    rationale: With almost no visibility only walking pace lets the vehicle stop within its sight distance.
    provenance: {source: human, model: "", reviewed: human}
    examples:
      fires:
        - {visibility_m: 10}
      quiet:
        - {visibility_m: 18}

  - id: 67
    name: sun_glare_slow
    category: weather
    condition: "not is_night and sun_altitude_deg > 0 and sun_altitude_deg < 20 and cloudiness < 40"
    action: {type: speed_factor, factor: 0.85}
    severity: low
    rationale: A low sun in a clear sky can blind the camera and hide road users ahead.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {sun_altitude_deg: 10, cloudiness: 10}
      quiet:
        - {sun_altitude_deg: 25, cloudiness: 10}
        - {sun_altitude_deg: 10, cloudiness: 50}

  - id: 68
    name: sun_glare_traffic_light_ahead
    category: weather
    condition: "not is_night and sun_altitude_deg > 0 and sun_altitude_deg < 20 and cloudiness < 40 and light_state != 'none' and light_distance_m < 60"
    action: {type: speed_factor, factor: 0.6}
    severity: medium
    rationale: Glare can wash out the colour of a traffic light, so approach it slowly.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {sun_altitude_deg: 10, cloudiness: 10, light_state: green, light_distance_m: 40}
      quiet:
        - {sun_altitude_deg: 10, cloudiness: 10, light_state: green, light_distance_m: 70}

  - id: 69
    name: rain_and_fog_slow
    category: weather
    condition: "precipitation >= 40 and fog_density_near >= 30"
    action: {type: speed_factor, factor: 0.5}
    severity: high
    rationale: Rain and fog together compound reduced grip with reduced sight distance.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: the fog within 50 m of the car (fog_density_near), not fog that starts beyond it (ClearNight and WetNight: from 75 m)'}
    examples:
      fires:
        - {precipitation: 50, fog_density_near: 40}
      quiet:
        - {precipitation: 50, fog_density_near: 25}

  - id: 90
    name: storm_building_ease_off
    category: weather
    condition: "weather_trend == 'worsening' and cloudiness >= 60"
    action: {type: speed_factor, factor: 0.9}
    severity: low
    rationale: A darkening sky with worsening weather signals rain to come, so stop pressing on.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {weather_trend: worsening, cloudiness: 70}
      quiet:
        - {weather_trend: stable, cloudiness: 70}
        - {weather_trend: worsening, cloudiness: 50}

  - id: 93
    name: approaching_storm_slow_down
    category: weather
    condition: "weather_trend == 'worsening' and (precipitation >= 30 or cloudiness >= 85)"
    action: {type: speed_factor, factor: 0.7}
    severity: high
    rationale: An approaching storm brings rising rain and gusts, so reduce speed before conditions deteriorate further.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {weather_trend: worsening, precipitation: 40, cloudiness: 80}
        - {weather_trend: worsening, precipitation: 10, cloudiness: 90}
      quiet:
        - {weather_trend: worsening, precipitation: 25, cloudiness: 80}
        - {weather_trend: stable, precipitation: 40, cloudiness: 80}

  - id: 94
    name: approaching_storm_longer_gap
    category: weather
    condition: "weather_trend == 'worsening' and precipitation >= 20 and lead_distance_m < 60"
    action: {type: time_gap, time_gap_s: 3.0, standstill_m: 4.0}
    severity: medium
    rationale: Before a storm arrives increase the gap to the vehicle ahead, since braking distances will grow.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {weather_trend: worsening, precipitation: 30, lead_distance_m: 20, ego_speed_kmh: 25, time_gap_s: 2.9}
      quiet:
        - {weather_trend: worsening, precipitation: 30, lead_distance_m: .inf, ego_speed_kmh: 25}

  - id: 95
    name: fog_thickening_slow
    category: weather
    condition: "weather_trend == 'worsening' and fog_density_near >= 20"
    action: {type: speed_factor, factor: 0.7}
    severity: medium
    rationale: Thickening fog will cut visibility further, so slow down early.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: the fog within 50 m of the car (fog_density_near), not fog that starts beyond it (ClearNight and WetNight: from 75 m)'}
    examples:
      fires:
        - {weather_trend: worsening, fog_density_near: 25}
      quiet:
        - {weather_trend: improving, fog_density_near: 25}

  - id: 96
    name: rain_stopped_road_still_wet
    category: weather
    condition: "weather_trend == 'improving' and wetness >= 30 and precipitation < 10"
    action: {type: speed_factor, factor: 0.85}
    severity: low
    rationale: After the rain stops the road stays slippery for a while, especially in patches.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {weather_trend: improving, wetness: 40, precipitation: 0}
      quiet:
        - {weather_trend: improving, wetness: 25, precipitation: 0}
