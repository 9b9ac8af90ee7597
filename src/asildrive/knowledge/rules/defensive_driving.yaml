# Defensive-driving rules (ids 130-149): speeding, oncoming vehicles, static obstacles, dense
# traffic, slow or parked leads, curves, junction approach speed, crossing vehicles and the last-
# resort emergency brake. Generated offline by the LLM, mapped to executable conditions/actions
# and reviewed by a human; rule 142 was written by the reviewer.

rules:
  - id: 130
    name: speeding_return_to_limit
    category: defensive_driving
    condition: "speed_over_limit_kmh > 3"
    action: {type: speed_factor, factor: 1.0}
    severity: medium
    rationale: Never exceed the speed limit; return to it.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {ego_speed_kmh: 35, speed_over_limit_kmh: 5}
      quiet:
        - {ego_speed_kmh: 32, speed_over_limit_kmh: 2}

  - id: 131
    name: speeding_well_over_limit
    category: defensive_driving
    condition: "speed_over_limit_kmh > 10"
    action: {type: speed_factor, factor: 0.9}
    severity: high
    rationale: Well over the limit, slow below it to recover a margin quickly.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {ego_speed_kmh: 42, speed_over_limit_kmh: 12}
      quiet:
        - {ego_speed_kmh: 38, speed_over_limit_kmh: 8}

  - id: 132
    name: oncoming_vehicle_while_offset_left
    category: defensive_driving
    condition: "center_offset_m > 0.5 and oncoming_vehicle_distance_m < 30"
    action: {type: lateral_offset, offset_m: -0.2, factor: 0.6}
    severity: high
    rationale: When the car is left of centre and a vehicle approaches, move back right and slow down.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {center_offset_m: 0.8, oncoming_vehicle_distance_m: 20, ego_speed_kmh: 25}
      quiet:
        - {center_offset_m: 0.3, oncoming_vehicle_distance_m: 20, ego_speed_kmh: 25}

  - id: 133
    name: static_obstacle_in_lane_stop
    category: defensive_driving
    condition: "static_obstacle_distance_m < 40"
    action: {type: stop_before, distance: static_obstacle_distance_m, margin_m: 4.0, decel_mps2: 2.5}
    severity: critical
    rationale: A static obstacle in the lane must never be hit; stop before it with a margin.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {static_obstacle_distance_m: 25, ego_speed_kmh: 30}
      quiet:
        - {static_obstacle_distance_m: 45, ego_speed_kmh: 30}

  - id: 134
    name: static_obstacle_ahead_slow
    category: defensive_driving
    condition: "static_obstacle_distance_m < 70"
    action: {type: speed_factor, factor: 0.6}
    severity: medium
    rationale: An obstacle further ahead in the lane warrants slowing early.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {static_obstacle_distance_m: 60}
      quiet:
        - {static_obstacle_distance_m: 75}

  - id: 135
    name: dense_traffic_slow
    category: defensive_driving
    condition: "traffic_density >= 0.7"
    action: {type: speed_factor, factor: 0.7}
    severity: medium
    rationale: In dense traffic vehicles brake and cut in suddenly.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {traffic_density: 0.8, vehicle_count: 10}
      quiet:
        - {traffic_density: 0.6, vehicle_count: 6}

  - id: 136
    name: many_vehicles_nearby
    category: defensive_driving
    condition: "vehicle_count >= 8"
    action: {type: speed_factor, factor: 0.8}
    severity: low
    rationale: With many vehicles close by there is more to monitor and less room to escape.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {vehicle_count: 9}
      quiet:
        - {vehicle_count: 7}

  - id: 137
    name: slow_or_parked_lead_stop_behind
    category: defensive_driving
    condition: "lead_distance_m < 40 and lead_speed_kmh < 5"
    action: {type: stop_before, distance: lead_distance_m, margin_m: 5.0, decel_mps2: 2.5}
    severity: high
    rationale: A stopped or parked vehicle ahead in the lane requires a planned stop behind it.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {lead_distance_m: 30, lead_speed_kmh: 0, lead_closing_speed_mps: 8, ego_speed_kmh: 28, time_gap_s: 3.9, ttc_s: 3.8}
      quiet:
        - {lead_distance_m: 30, lead_speed_kmh: 20, lead_closing_speed_mps: 2, ego_speed_kmh: 28, time_gap_s: 3.9, ttc_s: 15}

  - id: 138
    name: moderate_bend_slow
    category: defensive_driving
    condition: "abs(curvature_1pm) > 0.02"
    action: {type: speed_factor, factor: 0.8}
    severity: low
    rationale: Take bends at a speed that keeps lateral acceleration comfortable.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {is_curve: true, curvature_1pm: 0.03}
      quiet:
        - {is_curve: true, curvature_1pm: -0.015}

  - id: 139
    name: tight_bend_slow
    category: defensive_driving
    condition: "abs(curvature_1pm) > 0.05"
    action: {type: speed_factor, factor: 0.55}
    severity: medium
    rationale: A tight bend or turn needs a much lower speed to stay in lane.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {is_curve: true, curvature_1pm: -0.08}
      quiet:
        - {is_curve: true, curvature_1pm: 0.04}

  - id: 140
    name: junction_approach_too_fast
    category: defensive_driving
    condition: "approaching_intersection and intersection_distance_m < 25 and ego_speed_kmh > 0.8 * speed_limit_kmh"
    action: {type: speed_factor, factor: 0.8}
    severity: medium
    rationale: Do not enter a junction at full speed; arrive slowly enough to react.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {approaching_intersection: true, intersection_distance_m: 20, ego_speed_kmh: 28}
      quiet:
        - {approaching_intersection: true, intersection_distance_m: 20, ego_speed_kmh: 22}

  - id: 141
    name: crossing_vehicle_close_yield
    category: defensive_driving
    condition: "crossing_vehicle_distance_m < 15 and crossing_vehicle_arrival_s < 4 and not at_intersection"
    action: {type: yield, speed_kmh: 5.0}
    severity: high
    rationale: A vehicle crossing the path close ahead, for example from a driveway, must be let through.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: waiting cross traffic is not crossing (arrival time, not distance)'}
    examples:
      fires:
        - {crossing_vehicle_distance_m: 10, crossing_vehicle_arrival_s: 2, ego_speed_kmh: 25}
      quiet:
        - {crossing_vehicle_distance_m: 18, crossing_vehicle_arrival_s: 2, ego_speed_kmh: 25}
        - {crossing_vehicle_distance_m: 10, crossing_vehicle_arrival_s: .inf, ego_speed_kmh: 25}

  - id: 142
    name: emergency_brake_envelope
    category: defensive_driving
    # the distance to stop at 5 m/s^2 behind what the front distance measures, braking as hard
    # (v^2 - v_front^2) / 10, plus 2 m: a lead driving away at the ego's speed needs only the 2 m
    condition: "ego_speed_kmh > 5 and front_distance_m < 2 + max(0, (ego_speed_kmh / 3.6) * (ego_speed_kmh / 3.6) - (min(front_speed_kmh, ego_speed_kmh) / 3.6) * (min(front_speed_kmh, ego_speed_kmh) / 3.6)) / 10"
    action: {type: emergency_stop}
    severity: critical
    rationale: When the free space ahead is shorter than the distance needed to stop behind what is there, brake at full force.
    provenance: {source: human, model: "", reviewed: human}
    examples:
      fires:
        - {ego_speed_kmh: 30, front_distance_m: 7, front_speed_kmh: 0}
        - {ego_speed_kmh: 50, front_distance_m: 12, front_speed_kmh: 20}
      quiet:
        - {ego_speed_kmh: 30, front_distance_m: 10, front_speed_kmh: 0}
        - {ego_speed_kmh: 50, front_distance_m: 20, front_speed_kmh: 50}

  - id: 143
    name: obstacle_close_ahead_brake
    category: defensive_driving
    condition: "front_distance_m < 15 and front_distance_m + 3 < lead_distance_m and ego_speed_kmh > 15"
    action: {type: stop_before, distance: front_distance_m, margin_m: 3.0, decel_mps2: 3.0}
    severity: high
    rationale: An unexpected obstacle close ahead, nearer than any lead vehicle, calls for firm braking before it becomes an emergency.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {front_distance_m: 12, ego_speed_kmh: 25}
      quiet:
        - {front_distance_m: 18, ego_speed_kmh: 25}
        - {front_distance_m: 12, lead_distance_m: 13, time_gap_s: 1.9, ego_speed_kmh: 25}

  - id: 144
    name: lane_drift_slow
    category: defensive_driving
    condition: "abs(center_offset_m) > 1.2"
    action: {type: speed_factor, factor: 0.6}
    severity: high
    rationale: Drifting far from the lane centre risks leaving the lane; slow down while correcting.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {center_offset_m: -1.3}
      quiet:
        - {center_offset_m: 1.0}

  - id: 145
    name: large_heading_error_slow
    category: defensive_driving
    condition: "abs(heading_error_rad) > 0.35 and ego_speed_kmh > 10"
    action: {type: speed_factor, factor: 0.5}
    severity: medium
    rationale: A vehicle pointing well away from the lane direction must slow while it recovers.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {heading_error_rad: 0.4, ego_speed_kmh: 20}
      quiet:
        - {heading_error_rad: 0.3, ego_speed_kmh: 20}

  - id: 146
    name: narrow_lane_oncoming_slow
    category: defensive_driving
    condition: "lane_width_m < 3.0 and oncoming_vehicle_distance_m < 30"
    action: {type: speed_factor, factor: 0.6}
    severity: medium
    rationale: Meeting an oncoming vehicle on a narrow road leaves little lateral clearance.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {lane_width_m: 2.8, oncoming_vehicle_distance_m: 20}
      quiet:
        - {lane_width_m: 3.2, oncoming_vehicle_distance_m: 20}
