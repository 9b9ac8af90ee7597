# Pedestrian rules (ids 20-41): crosswalks, pedestrians in the path, pedestrians near the road,
# reduced visibility and wet roads. Generated offline by the LLM, mapped to executable
# conditions/actions and reviewed by a human. pedestrian_distance_m is the nearest pedestrian
# ahead (inf: none), pedestrian_path_distance_m the nearest one in the path (the in-path rules
# stop before that one, not before a walker on the sidewalk nearer by).

rules:
  - id: 20
    name: crosswalk_pedestrian_stop_at_line
    category: pedestrians
    condition: "pedestrian_on_crosswalk and crosswalk_ahead"
    action: {type: stop_before, distance: crosswalk_distance_m, margin_m: 2.0, decel_mps2: 2.5}
    severity: critical
    rationale: A pedestrian on the crosswalk ahead has right of way; stop before the crosswalk.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {pedestrian_on_crosswalk: true, crosswalk_ahead: true, crosswalk_distance_m: 20, pedestrian_distance_m: 22, ego_speed_kmh: 30}
      quiet:
        - {pedestrian_on_crosswalk: false, crosswalk_ahead: true, crosswalk_distance_m: 20, pedestrian_near_road: true, pedestrian_distance_m: 22, ego_speed_kmh: 30}

  - id: 21
    name: crosswalk_pedestrian_keep_clear
    category: pedestrians
    condition: "pedestrian_on_crosswalk"
    action: {type: stop_before, distance: pedestrian_path_distance_m, margin_m: 5.0, decel_mps2: 3.0}
    severity: critical
    rationale: Never drive onto a crosswalk occupied by a pedestrian; hold well short of the pedestrian.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: the distance of the pedestrian in the path, not of the nearest pedestrian anywhere ahead'}
    examples:
      fires:
        - {pedestrian_on_crosswalk: true, pedestrian_path_distance_m: 18, ego_speed_kmh: 25}
      quiet:
        - {pedestrian_on_crosswalk: false, pedestrian_near_road: true, pedestrian_path_distance_m: 18, ego_speed_kmh: 25}

  - id: 22
    name: pedestrian_in_path_emergency_stop
    category: pedestrians
    condition: "pedestrian_in_path and pedestrian_path_distance_m < 8 and ego_speed_kmh > 1"
    action: {type: emergency_stop}
    severity: critical
    rationale: A pedestrian this close in the path leaves no room for a comfortable stop; brake at full force.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: the distance of the pedestrian in the path, not of the nearest pedestrian anywhere ahead'}
    examples:
      fires:
        - {pedestrian_in_path: true, pedestrian_path_distance_m: 6, ego_speed_kmh: 20}
      quiet:
        - {pedestrian_in_path: true, pedestrian_path_distance_m: 9, ego_speed_kmh: 20}

  - id: 23
    name: pedestrian_in_path_stop
    category: pedestrians
    condition: "pedestrian_in_path and pedestrian_path_distance_m < 15"
    action: {type: stop_before, distance: pedestrian_path_distance_m, margin_m: 4.0, decel_mps2: 2.5}
    severity: critical
    rationale: A pedestrian in or crossing the lane close ahead means the vehicle must stop short of them and wait.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: the distance of the pedestrian in the path, not of the nearest pedestrian anywhere ahead'}
    examples:
      fires:
        - {pedestrian_in_path: true, pedestrian_path_distance_m: 12, ego_speed_kmh: 25}
        - {pedestrian_in_path: true, pedestrian_path_distance_m: 4, ego_speed_kmh: 0}
      quiet:
        - {pedestrian_in_path: true, pedestrian_path_distance_m: 16, ego_speed_kmh: 25}

  - id: 24
    name: pedestrian_in_path_brake_early
    category: pedestrians
    condition: "pedestrian_in_path and pedestrian_path_distance_m < 40"
    action: {type: stop_before, distance: pedestrian_path_distance_m, margin_m: 6.0, decel_mps2: 2.5}
    severity: high
    rationale: A pedestrian in the path further ahead calls for a smooth stop that ends well short of them.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: the distance of the pedestrian in the path, not of the nearest pedestrian anywhere ahead'}
    examples:
      fires:
        - {pedestrian_in_path: true, pedestrian_path_distance_m: 30, ego_speed_kmh: 30}
      quiet:
        - {pedestrian_in_path: true, pedestrian_path_distance_m: 45, ego_speed_kmh: 30}

  - id: 25
    name: crosswalk_pedestrian_pass_at_walking_pace
    category: pedestrians
    condition: "crosswalk_pedestrian_pass_m < 30"
    action: {type: approach, distance: crosswalk_pedestrian_pass_m, factor: 1.0, cap_kmh: 3.0, decel_mps2: 2.0}
    severity: high
    rationale: Pass a pedestrian on a crosswalk, one standing at its end beside the lane or crossing the next road, at walking pace (below 1 m/s), never at speed.
    provenance: {source: human, model: "", reviewed: human, added: 'issue 16: the crosswalk oracle fails a pass above 1 m/s within 3 m + half a car of a pedestrian on a crossing, and rule 20 yields only to one in the path', revised: 'issue 16: 3.0 km/h (was 3.4): the speed PI overshoots a creep target by up to 11 % (town_13 seed 0 and town_01 seed 1: 1.05 m/s under a 3.4 km/h cap, past the walker)'}
    examples:
      fires:
        - {crosswalk_pedestrian_pass_m: 12, speed_limit_kmh: 30, ego_speed_kmh: 25}
      quiet:
        - {crosswalk_pedestrian_pass_m: .inf, speed_limit_kmh: 30, ego_speed_kmh: 25}

  - id: 26
    name: pedestrian_near_road_slow
    category: pedestrians
    condition: "pedestrian_near_road and pedestrian_distance_m < 20"
    action: {type: speed_factor, factor: 0.75}
    severity: medium
    rationale: A pedestrian at the kerb may step into the road without looking.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {pedestrian_near_road: true, pedestrian_distance_m: 15, ego_speed_kmh: 30}
      quiet:
        - {pedestrian_near_road: true, pedestrian_distance_m: 25, ego_speed_kmh: 30}

  - id: 27
    name: pedestrian_crowd_slow
    category: pedestrians
    condition: "pedestrian_count >= 3"
    action: {type: speed_factor, factor: 0.6}
    severity: medium
    rationale: Groups of pedestrians are less predictable and one may be hidden behind another.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: pedestrian_count counts those ahead (within +-60 deg or in the path), not those behind the car'}
    examples:
      fires:
        - {pedestrian_count: 4, pedestrian_near_road: true, pedestrian_distance_m: 20}
      quiet:
        - {pedestrian_count: 2, pedestrian_near_road: true, pedestrian_distance_m: 20}

  - id: 28
    name: pedestrian_low_visibility_slow
    category: pedestrians
    condition: "pedestrian_near_road and (fog_density_near >= 30 or visibility_m < 50)"
    action: {type: speed_factor, factor: 0.5}
    severity: high
    rationale: In fog or poor visibility pedestrians are seen late, so pass them at a much lower speed.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: the fog within 50 m of the car (fog_density_near), not fog that starts beyond it (ClearNight and WetNight: from 75 m)'}
    examples:
      fires:
        - {pedestrian_near_road: true, pedestrian_distance_m: 20, fog_density_near: 50, visibility_m: 40}
      quiet:
        - {pedestrian_near_road: true, pedestrian_distance_m: 20, fog_density_near: 25, visibility_m: 60}

  - id: 29
    name: pedestrian_in_path_wet_road
    category: pedestrians
    condition: "pedestrian_in_path and pedestrian_path_distance_m < 50 and (precipitation >= 50 or wetness >= 50)"
    action: {type: stop_before, distance: pedestrian_path_distance_m, margin_m: 6.0, decel_mps2: 1.8}
    severity: critical
    rationale: On a wet road braking for a pedestrian must begin earlier because grip is reduced.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: the distance of the pedestrian in the path, not of the nearest pedestrian anywhere ahead'}
    examples:
      fires:
        - {pedestrian_in_path: true, pedestrian_path_distance_m: 45, precipitation: 70, ego_speed_kmh: 30}
      quiet:
        - {pedestrian_in_path: true, pedestrian_path_distance_m: 45, precipitation: 40, wetness: 40, ego_speed_kmh: 30}

  - id: 31
    name: crosswalk_with_pedestrians_nearby
    category: pedestrians
    condition: "crosswalk_ahead and crosswalk_distance_m < 30 and pedestrian_count >= 1 and abs(pedestrian_distance_m - crosswalk_distance_m) < 8"
    action: {type: speed_factor, factor: 0.6}
    severity: medium
    rationale: A pedestrian near a crosswalk may start crossing, so approach it ready to stop.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: the nearest pedestrian ahead within 8 m of the crosswalk (was any pedestrian within 30 m, behind the car too)'}
    examples:
      fires:
        - {crosswalk_ahead: true, crosswalk_distance_m: 20, pedestrian_count: 1, pedestrian_distance_m: 23, ego_speed_kmh: 30}
      quiet:
        - {crosswalk_ahead: true, crosswalk_distance_m: 20, pedestrian_count: 0, ego_speed_kmh: 30}
        - {crosswalk_ahead: true, crosswalk_distance_m: 20, pedestrian_count: 1, pedestrian_distance_m: 5, ego_speed_kmh: 30}

  - id: 32
    name: crosswalk_low_visibility_slow
    category: pedestrians
    condition: "crosswalk_ahead and crosswalk_distance_m < 25 and (visibility_m < 60 or fog_density_near >= 40)"
    action: {type: speed_factor, factor: 0.5}
    severity: high
    rationale: Pedestrians on a crosswalk are hard to see in poor visibility, so cross it slowly.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: the fog within 50 m of the car (fog_density_near), not fog that starts beyond it (ClearNight and WetNight: from 75 m)'}
    examples:
      fires:
        - {crosswalk_ahead: true, crosswalk_distance_m: 15, visibility_m: 45}
      quiet:
        - {crosswalk_ahead: true, crosswalk_distance_m: 15, visibility_m: 70}

  - id: 33
    name: yield_to_pedestrians_in_junction
    category: pedestrians
    condition: "at_intersection and pedestrian_in_path"
    action: {type: yield, speed_kmh: 5.0}
    severity: high
    rationale: Turning traffic must yield to pedestrians crossing at the junction.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {at_intersection: true, pedestrian_in_path: true, pedestrian_distance_m: 20, ego_speed_kmh: 15}
      quiet:
        - {at_intersection: true, pedestrian_near_road: true, pedestrian_distance_m: 20, ego_speed_kmh: 15}

  - id: 34
    name: occluded_pedestrian_risk
    category: pedestrians
    condition: "static_obstacle_distance_m < 30 and pedestrian_count >= 1"
    action: {type: speed_factor, factor: 0.6}
    severity: medium
    rationale: A pedestrian may step out from behind a parked car or obstacle.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {static_obstacle_distance_m: 20, pedestrian_count: 1}
      quiet:
        - {static_obstacle_distance_m: 35, pedestrian_count: 1}

  - id: 36
    name: pedestrians_in_rain_slow
    category: pedestrians
    condition: "pedestrian_near_road and precipitation >= 40"
    action: {type: speed_factor, factor: 0.65}
    severity: medium
    rationale: Pedestrians hurrying in the rain under umbrellas pay less attention to traffic.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {pedestrian_near_road: true, pedestrian_distance_m: 25, precipitation: 60}
      quiet:
        - {pedestrian_near_road: true, pedestrian_distance_m: 25, precipitation: 35}

  - id: 38
    name: pedestrian_close_to_kerb
    category: pedestrians
    condition: "pedestrian_near_road and pedestrian_distance_m < 10"
    action: {type: speed_factor, factor: 0.5}
    severity: high
    rationale: Passing a pedestrian right at the kerb leaves no reaction time if they step out.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {pedestrian_near_road: true, pedestrian_distance_m: 8, ego_speed_kmh: 25}
      quiet:
        - {pedestrian_near_road: true, pedestrian_distance_m: 12, ego_speed_kmh: 25}

  - id: 39
    name: pedestrian_in_path_low_visibility
    category: pedestrians
    condition: "pedestrian_in_path and pedestrian_path_distance_m < 50 and (fog_density_near >= 40 or visibility_m < 40)"
    action: {type: stop_before, distance: pedestrian_path_distance_m, margin_m: 6.0, decel_mps2: 2.0}
    severity: critical
    rationale: A pedestrian in the path in fog is detected late, so brake earlier and keep a larger margin.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: the distance of the pedestrian in the path, not of the nearest pedestrian anywhere ahead; issue 16: the fog within 50 m of the car (fog_density_near), not fog that starts beyond it (ClearNight and WetNight: from 75 m)'}
    examples:
      fires:
        - {pedestrian_in_path: true, pedestrian_path_distance_m: 40, fog_density_near: 60, ego_speed_kmh: 30}
      quiet:
        - {pedestrian_in_path: true, pedestrian_path_distance_m: 40, fog_density_near: 30, visibility_m: 60, ego_speed_kmh: 30}
