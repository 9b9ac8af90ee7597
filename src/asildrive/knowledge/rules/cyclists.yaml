# Cyclist rules (ids 42-51): passing with clearance, holding back, cyclists close ahead, groups,
# night, rain and junctions. Generated offline by the LLM, mapped to executable
# conditions/actions and reviewed by a human. lateral_offset > 0 shifts the ego to the left.

rules:
  - id: 42
    name: cyclist_in_lane_pass_with_clearance
    category: cyclists
    condition: "cyclist_in_lane and cyclist_distance_m < 30 and oncoming_vehicle_distance_m > 50"
    action: {type: lateral_offset, offset_m: 0.8, factor: 0.6}
    severity: medium
    rationale: Give a cyclist in the lane extra lateral room and pass slowly when the oncoming lane is clear.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {cyclist_in_lane: true, cyclist_distance_m: 20, cyclist_count: 1, ego_speed_kmh: 28}
      quiet:
        - {cyclist_in_lane: true, cyclist_distance_m: 20, cyclist_count: 1, oncoming_vehicle_distance_m: 40, ego_speed_kmh: 28}

  - id: 43
    name: cyclist_in_lane_hold_back_oncoming
    category: cyclists
    condition: "cyclist_in_lane and cyclist_distance_m < 30 and oncoming_vehicle_distance_m <= 50"
    action: {type: stop_before, distance: cyclist_distance_m, margin_m: 6.0, decel_mps2: 2.0}
    severity: high
    rationale: Do not squeeze past a cyclist while oncoming traffic blocks a safe pass; stay behind.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {cyclist_in_lane: true, cyclist_distance_m: 20, oncoming_vehicle_distance_m: 40, ego_speed_kmh: 28}
      quiet:
        - {cyclist_in_lane: true, cyclist_distance_m: 20, oncoming_vehicle_distance_m: 60, ego_speed_kmh: 28}

  - id: 44
    name: cyclist_in_lane_keep_distance
    category: cyclists
    condition: "cyclist_in_lane and cyclist_distance_m < 12"
    action: {type: stop_before, distance: cyclist_distance_m, margin_m: 4.0, decel_mps2: 2.5}
    severity: high
    rationale: A cyclist can wobble or fall, so never close up tightly behind one.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {cyclist_in_lane: true, cyclist_distance_m: 9, ego_speed_kmh: 20}
      quiet:
        - {cyclist_in_lane: true, cyclist_distance_m: 14, ego_speed_kmh: 20}

  - id: 45
    name: cyclist_very_close_emergency_stop
    category: cyclists
    condition: "cyclist_in_lane and cyclist_distance_m < 4 and ego_speed_kmh > 3"
    action: {type: emergency_stop}
    severity: critical
    rationale: A cyclist this close in the lane while moving is an imminent collision.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {cyclist_in_lane: true, cyclist_distance_m: 3, ego_speed_kmh: 15}
      quiet:
        - {cyclist_in_lane: true, cyclist_distance_m: 5, ego_speed_kmh: 15}

  - id: 46
    name: cyclist_close_ahead_slow
    category: cyclists
    condition: "cyclist_distance_m < 20"
    action: {type: speed_factor, factor: 0.7}
    severity: medium
    rationale: A cyclist close ahead may swerve around potholes or parked cars without signalling.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {cyclist_distance_m: 15, cyclist_count: 1}
      quiet:
        - {cyclist_distance_m: 25, cyclist_count: 1}

  - id: 47
    name: cyclist_group_slow
    category: cyclists
    condition: "cyclist_count >= 2"
    action: {type: speed_factor, factor: 0.6}
    severity: medium
    rationale: Several cyclists together ride side by side and overtake each other unpredictably.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: cyclist_count counts those ahead (within +-60 deg or in the path), not those behind the car'}
    examples:
      fires:
        - {cyclist_count: 3, cyclist_distance_m: 25}
      quiet:
        - {cyclist_count: 1, cyclist_distance_m: 25}

  - id: 48
    name: cyclist_at_night_slow
    category: cyclists
    condition: "is_night and cyclist_distance_m < 40"
    action: {type: speed_factor, factor: 0.55}
    severity: high
    rationale: Cyclists are poorly lit at night and their distance and speed are hard to judge.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {is_night: true, cyclist_distance_m: 30, cyclist_count: 0}
      quiet:
        - {is_night: true, cyclist_distance_m: 45}
        - {is_night: false, cyclist_distance_m: 30}

  - id: 50
    name: cyclist_in_rain_slow
    category: cyclists
    condition: "cyclist_distance_m < 30 and (precipitation >= 40 or wetness >= 60)"
    action: {type: speed_factor, factor: 0.6}
    severity: medium
    rationale: Cyclists can slip on wet roads and often ride with poor visibility under hoods.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {cyclist_distance_m: 25, precipitation: 50}
      quiet:
        - {cyclist_distance_m: 25, precipitation: 30, wetness: 50}

  - id: 51
    name: cyclist_at_junction_slow
    category: cyclists
    condition: "(at_intersection or approaching_intersection and intersection_distance_m < 30) and cyclist_distance_m < 25"
    action: {type: speed_factor, factor: 0.5}
    severity: high
    rationale: At junctions cyclists cross, filter or go straight beside turning cars, so slow down.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {approaching_intersection: true, intersection_distance_m: 20, cyclist_distance_m: 15}
      quiet:
        - {approaching_intersection: true, intersection_distance_m: 40, cyclist_distance_m: 15}
