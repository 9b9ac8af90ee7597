# Night-time rules (ids 100-114): general night speed reduction and night combined with rain,
# fog, pedestrians, curves, crosswalks, oncoming glare and obstacles. Generated offline by the
# LLM, mapped to executable conditions/actions and reviewed by a human.

rules:
  - id: 100
    name: night_reduce_speed
    category: night
    condition: "is_night"
    action: {type: speed_factor, factor: 0.85}
    severity: low
    rationale: At night the headlights limit how far ahead hazards can be seen.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {is_night: true, sun_altitude_deg: -20}
      quiet:
        - {is_night: false, sun_altitude_deg: -2}

  - id: 101
    name: night_rain_slow
    category: night
    condition: "is_night and precipitation >= 30"
    action: {type: speed_factor, factor: 0.6}
    severity: high
    rationale: Rain at night adds glare from wet surfaces to already short sight distances.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {is_night: true, precipitation: 40}
      quiet:
        - {is_night: true, precipitation: 25}

  - id: 102
    name: night_pedestrians_slow
    category: night
    condition: "is_night and pedestrian_near_road"
    action: {type: speed_factor, factor: 0.6}
    severity: high
    rationale: Pedestrians at night are easily missed, especially in dark clothing.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {is_night: true, pedestrian_near_road: true, pedestrian_distance_m: 25}
      quiet:
        - {is_night: true, pedestrian_near_road: false, pedestrian_distance_m: 40}

  - id: 104
    name: night_pedestrian_in_path_stop_early
    category: night
    condition: "is_night and pedestrian_in_path and pedestrian_path_distance_m < 50"
    action: {type: stop_before, distance: pedestrian_path_distance_m, margin_m: 6.0, decel_mps2: 2.0}
    severity: critical
    rationale: A pedestrian in the path at night may be seen late, so begin braking at once with a large margin.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: the distance of the pedestrian in the path, not of the nearest pedestrian anywhere ahead'}
    examples:
      fires:
        - {is_night: true, pedestrian_in_path: true, pedestrian_path_distance_m: 45, ego_speed_kmh: 30}
      quiet:
        - {is_night: true, pedestrian_in_path: true, pedestrian_path_distance_m: 55, ego_speed_kmh: 30}

  - id: 105
    name: night_poor_visibility_slow
    category: night
    condition: "is_night and visibility_m < 40"
    action: {type: speed_factor, factor: 0.5}
    severity: high
    rationale: On a poorly lit road at night speed must match the short range of the headlights.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {is_night: true, visibility_m: 30}
      quiet:
        - {is_night: true, visibility_m: 45}

  - id: 106
    name: night_curve_slow
    category: night
    condition: "is_night and is_curve"
    action: {type: speed_factor, factor: 0.7}
    severity: medium
    rationale: Headlights do not light the road around a bend, so hazards there appear late.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {is_night: true, is_curve: true, curvature_1pm: 0.02}
      quiet:
        - {is_night: true, is_curve: false}

  - id: 107
    name: night_fog_slow
    category: night
    condition: "is_night and fog_density_near >= 20"
    action: {type: speed_factor, factor: 0.5}
    severity: high
    rationale: Fog scatters headlight beams at night and shortens sight distance drastically.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: the fog within 50 m of the car (fog_density_near), not fog that starts beyond it (ClearNight and WetNight: from 75 m)'}
    examples:
      fires:
        - {is_night: true, fog_density_near: 30}
      quiet:
        - {is_night: true, fog_density_near: 15}

  - id: 108
    name: night_wet_road_glare
    category: night
    condition: "is_night and wetness >= 50"
    action: {type: speed_factor, factor: 0.7}
    severity: medium
    rationale: A wet road at night reflects lights and hides lane markings and obstacles.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {is_night: true, wetness: 60}
      quiet:
        - {is_night: true, wetness: 40}

  - id: 111
    name: night_crosswalk_slow
    category: night
    condition: "is_night and crosswalk_ahead and crosswalk_distance_m < 30"
    action: {type: speed_factor, factor: 0.55}
    severity: medium
    rationale: Pedestrians stepping onto a crosswalk at night are hard to see until late.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {is_night: true, crosswalk_ahead: true, crosswalk_distance_m: 20}
      quiet:
        - {is_night: true, crosswalk_ahead: true, crosswalk_distance_m: 35}

  - id: 112
    name: night_oncoming_glare
    category: night
    condition: "is_night and oncoming_vehicle_distance_m < 40"
    action: {type: speed_factor, factor: 0.8}
    severity: low
    rationale: Oncoming headlights dazzle the camera and hide what is beside the road.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {is_night: true, oncoming_vehicle_distance_m: 30}
      quiet:
        - {is_night: true, oncoming_vehicle_distance_m: 50}

  - id: 114
    name: night_static_obstacle_slow
    category: night
    condition: "is_night and static_obstacle_distance_m < 50"
    action: {type: speed_factor, factor: 0.5}
    severity: high
    rationale: An unlit obstacle in the lane at night is recognised late.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {is_night: true, static_obstacle_distance_m: 45}
      quiet:
        - {is_night: true, static_obstacle_distance_m: 55}
