# Traffic-signal rules (ids 1-19): red, yellow, unknown and green light handling.
# Generated offline by the LLM, mapped to executable conditions/actions and reviewed by a human.
# Distances in m, speeds in km/h; light_distance_m is the distance to the stop line of the light
# governing the ego lane.

rules:
  - id: 1
    name: red_light_stop_at_line
    category: traffic_signals
    condition: "light_state == 'red' and light_distance_m >= 0 and light_distance_m < 50"
    action: {type: stop_before, distance: light_distance_m, margin_m: 2.0, decel_mps2: 2.5}
    severity: critical
    rationale: A red light requires a full stop before the stop line.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {light_state: red, light_distance_m: 30, ego_speed_kmh: 30}
      quiet:
        - {light_state: red, light_distance_m: 55, ego_speed_kmh: 30}
        - {light_state: green, light_distance_m: 30, ego_speed_kmh: 30}

  - id: 2
    name: red_light_ahead_reduce_speed
    category: traffic_signals
    condition: "light_state == 'red' and light_distance_m >= 50 and light_distance_m < 80"
    action: {type: speed_factor, factor: 0.7}
    severity: medium
    rationale: Coasting down early towards a red light avoids late hard braking at the line.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {light_state: red, light_distance_m: 65, ego_speed_kmh: 30}
      quiet:
        - {light_state: red, light_distance_m: 85, ego_speed_kmh: 30}

  - id: 3
    name: red_light_far_ease_off
    category: traffic_signals
    condition: "light_state == 'red' and light_distance_m >= 80 and light_distance_m < 120"
    action: {type: speed_factor, factor: 0.85}
    severity: low
    rationale: A red light far ahead is a reason to stop accelerating and ease off.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {light_state: red, light_distance_m: 100, ego_speed_kmh: 30}
      quiet:
        - {light_state: yellow, light_distance_m: 100, ego_speed_kmh: 30}

  - id: 4
    name: red_light_hold_at_line
    category: traffic_signals
    condition: "light_state == 'red' and light_distance_m >= 0 and light_distance_m < 5 and ego_speed_kmh < 12"
    action: {type: stop}
    severity: critical
    rationale: At the stop line of a red light hold the vehicle stopped until the light changes.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {light_state: red, light_distance_m: 3, ego_speed_kmh: 0}
      quiet:
        - {light_state: red, light_distance_m: 6, ego_speed_kmh: 0}
        - {light_state: green, light_distance_m: 3, ego_speed_kmh: 0}
        - {light_state: red, light_distance_m: 3, ego_speed_kmh: 30}

  - id: 5
    name: yellow_light_stop_if_possible
    category: traffic_signals
    condition: "light_state == 'yellow' and light_distance_m < 50 and light_distance_m > (ego_speed_kmh / 3.6) * (ego_speed_kmh / 3.6) / 6 + 2"
    action: {type: stop_before, distance: light_distance_m, margin_m: 2.0, decel_mps2: 3.0}
    severity: high
    rationale: On yellow stop when the line can still be reached with comfortable braking, otherwise clear the junction.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {light_state: yellow, light_distance_m: 30, ego_speed_kmh: 30}
      quiet:
        - {light_state: yellow, light_distance_m: 12, ego_speed_kmh: 30}

  - id: 6
    name: yellow_light_ahead_prepare_to_stop
    category: traffic_signals
    condition: "light_state == 'yellow' and light_distance_m >= 50 and light_distance_m < 80"
    action: {type: speed_factor, factor: 0.8}
    severity: medium
    rationale: A yellow light further ahead will be red on arrival, so slow down and prepare to stop.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {light_state: yellow, light_distance_m: 60, ego_speed_kmh: 30}
      quiet:
        - {light_state: yellow, light_distance_m: 90, ego_speed_kmh: 30}

  - id: 8
    name: yellow_light_wet_road_stop_early
    category: traffic_signals
    condition: "light_state == 'yellow' and (precipitation >= 50 or wetness >= 50) and light_distance_m < 60 and light_distance_m > (ego_speed_kmh / 3.6) * (ego_speed_kmh / 3.6) / 4 + 2"
    action: {type: stop_before, distance: light_distance_m, margin_m: 2.0, decel_mps2: 2.0}
    severity: high
    rationale: On a wet road braking for a yellow light must start earlier and be gentler to avoid skidding.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {light_state: yellow, light_distance_m: 40, ego_speed_kmh: 30, precipitation: 60}
      quiet:
        - {light_state: yellow, light_distance_m: 40, ego_speed_kmh: 30, precipitation: 45, wetness: 45}

  - id: 9
    name: unknown_light_treat_as_stop
    category: traffic_signals
    condition: "light_state == 'unknown' and light_distance_m < 40"
    action: {type: yield, speed_kmh: 8.0}
    severity: high
    rationale: An unreadable or dark signal must be treated like an all-way stop and approached at walking pace.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {light_state: unknown, light_distance_m: 25, ego_speed_kmh: 25}
      quiet:
        - {light_state: unknown, light_distance_m: 45, ego_speed_kmh: 25}

  - id: 11
    name: unknown_light_ahead_slow
    category: traffic_signals
    condition: "light_state == 'unknown' and light_distance_m >= 40 and light_distance_m < 80"
    action: {type: speed_factor, factor: 0.6}
    severity: medium
    rationale: When the state of a signal ahead cannot be determined slow down until it can be read.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {light_state: unknown, light_distance_m: 60, ego_speed_kmh: 30}
      quiet:
        - {light_state: unknown, light_distance_m: 85, ego_speed_kmh: 30}

  - id: 12
    name: green_light_crossing_vehicle_yield
    category: traffic_signals
    condition: "light_state == 'green' and light_distance_m < 30 and crossing_vehicle_distance_m < 20 and crossing_vehicle_arrival_s < 4"
    action: {type: yield, speed_kmh: 8.0}
    severity: high
    rationale: A green light does not guarantee a clear junction; give way to a vehicle still crossing or running its red.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: waiting cross traffic is not crossing (arrival time, not distance)'}
    examples:
      fires:
        - {light_state: green, light_distance_m: 15, crossing_vehicle_distance_m: 12, crossing_vehicle_arrival_s: 2, ego_speed_kmh: 28}
      quiet:
        - {light_state: green, light_distance_m: 15, crossing_vehicle_distance_m: 25, crossing_vehicle_arrival_s: 2, ego_speed_kmh: 28}
        - {light_state: green, light_distance_m: 15, crossing_vehicle_distance_m: 8, crossing_vehicle_arrival_s: .inf, ego_speed_kmh: 28}

  - id: 13
    name: red_light_heavy_rain_stop_now
    category: traffic_signals
    condition: "light_state == 'red' and (precipitation >= 60 or wetness >= 70) and light_distance_m >= 0 and light_distance_m < 15"
    action: {type: stop_before, distance: light_distance_m, margin_m: 2.0, decel_mps2: 1.5}
    severity: critical
    rationale: In heavy rain a red light close ahead calls for a gentle controlled stop before the line rather than late braking on a slippery road.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {light_state: red, light_distance_m: 9, precipitation: 85, wetness: 100, ego_speed_kmh: 20}
        - {light_state: red, light_distance_m: 2, precipitation: 85, wetness: 100, ego_speed_kmh: 0}
      quiet:
        - {light_state: red, light_distance_m: 18, precipitation: 85, wetness: 100, ego_speed_kmh: 20}
        - {light_state: red, light_distance_m: 9, precipitation: 55, wetness: 65, ego_speed_kmh: 20}

  - id: 14
    name: red_light_heavy_rain_stop_early
    category: traffic_signals
    condition: "light_state == 'red' and (precipitation >= 50 or wetness >= 50) and light_distance_m >= 0 and light_distance_m < 70"
    action: {type: stop_before, distance: light_distance_m, margin_m: 3.0, decel_mps2: 1.8}
    severity: critical
    rationale: In heavy rain stopping distances grow, so braking for a red light starts earlier and gentler.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {light_state: red, light_distance_m: 60, precipitation: 80, ego_speed_kmh: 30}
      quiet:
        - {light_state: red, light_distance_m: 60, precipitation: 40, wetness: 40, ego_speed_kmh: 30}

  - id: 15
    name: red_light_low_visibility_stop_early
    category: traffic_signals
    condition: "light_state == 'red' and (fog_density_near >= 40 or visibility_m < 50) and light_distance_m >= 0 and light_distance_m < 70"
    action: {type: stop_before, distance: light_distance_m, margin_m: 2.5, decel_mps2: 2.0}
    severity: critical
    rationale: In fog the queue or stop line behind a red light is seen late, so brake earlier and gentler.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: the fog within 50 m of the car (fog_density_near), not fog that starts beyond it (ClearNight and WetNight: from 75 m)'}
    examples:
      fires:
        - {light_state: red, light_distance_m: 60, fog_density_near: 60, ego_speed_kmh: 30}
      quiet:
        - {light_state: red, light_distance_m: 60, fog_density_near: 30, visibility_m: 70, ego_speed_kmh: 30}
