# Intersection rules (ids 70-89): stop and yield junctions, crossing vehicles, unobservable
# cross traffic, keeping the junction clear, and weather- and night-dependent junction approach.
# Generated offline by the LLM, mapped to executable conditions/actions and reviewed by a human.
# intersection_distance_m is the distance to the junction entry (stop line).

rules:
  - id: 70
    name: stop_sign_full_stop
    category: intersections
    condition: "junction_control == 'stop' and approaching_intersection and intersection_distance_m < 30 and ego_speed_kmh > 1"
    action: {type: stop_before, distance: intersection_distance_m, margin_m: 1.5, decel_mps2: 2.0}
    severity: critical
    rationale: A stop sign requires a full stop at the line; once stopped the vehicle may creep on.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: released below 1 km/h, a stop (at 3 km/h the car crept on without ever stopping: 0.5 m/s is the stop oracle)'}
    examples:
      fires:
        - {junction_control: stop, approaching_intersection: true, intersection_distance_m: 20, ego_speed_kmh: 25}
        - {junction_control: stop, approaching_intersection: true, intersection_distance_m: 3, ego_speed_kmh: 2.5}
      quiet:
        - {junction_control: stop, approaching_intersection: true, intersection_distance_m: 20, ego_speed_kmh: 0.5}

  - id: 71
    name: yield_sign_slow_approach
    category: intersections
    condition: "junction_control == 'yield' and approaching_intersection and intersection_distance_m < 30"
    action: {type: speed_cap, kmh: 15.0}
    severity: medium
    rationale: At a give-way junction approach slowly enough to stop for priority traffic.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {junction_control: yield, approaching_intersection: true, intersection_distance_m: 25, ego_speed_kmh: 28}
      quiet:
        - {junction_control: yield, approaching_intersection: true, intersection_distance_m: 35, ego_speed_kmh: 28}

  - id: 72
    name: give_way_to_crossing_traffic
    category: intersections
    condition: "junction_control in ['yield', 'stop'] and approaching_intersection and intersection_distance_m < 30 and crossing_vehicle_arrival_s < 6.5"
    action: {type: stop_before, distance: intersection_distance_m, margin_m: 1.5, decel_mps2: 2.5}
    severity: critical
    rationale: At a stop or give-way junction wait at the line while a crossing vehicle would arrive within the critical gap (6.5 s, HCM through movement from a minor road).
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: waiting cross traffic is not crossing (arrival time, not distance)'}
    examples:
      fires:
        - {junction_control: yield, approaching_intersection: true, intersection_distance_m: 10, crossing_vehicle_distance_m: 20, crossing_vehicle_arrival_s: 3, ego_speed_kmh: 10}
      quiet:
        - {junction_control: priority, approaching_intersection: true, intersection_distance_m: 10, crossing_vehicle_distance_m: 20, crossing_vehicle_arrival_s: 3, ego_speed_kmh: 10}
        - {junction_control: stop, approaching_intersection: true, intersection_distance_m: 10, crossing_vehicle_distance_m: 35, crossing_vehicle_arrival_s: 8, ego_speed_kmh: 2}
        - {junction_control: stop, approaching_intersection: true, intersection_distance_m: 1, crossing_vehicle_distance_m: 12, crossing_vehicle_arrival_s: .inf, ego_speed_kmh: 0}

  - id: 73
    name: crossing_vehicle_in_junction_emergency
    category: intersections
    condition: "at_intersection and crossing_vehicle_distance_m < 8 and crossing_vehicle_arrival_s < 3 and ego_speed_kmh > 3"
    action: {type: emergency_stop}
    severity: critical
    rationale: A vehicle crossing the path this close inside the junction is an imminent side collision.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: waiting cross traffic is not crossing (arrival time, not distance)'}
    examples:
      fires:
        - {at_intersection: true, crossing_vehicle_distance_m: 6, crossing_vehicle_arrival_s: 1, ego_speed_kmh: 15}
      quiet:
        - {at_intersection: true, crossing_vehicle_distance_m: 10, ego_speed_kmh: 15}

  - id: 74
    name: uncontrolled_junction_caution
    category: intersections
    condition: "junction_control == 'none' and approaching_intersection and intersection_distance_m < 30"
    action: {type: speed_factor, factor: 0.7}
    severity: medium
    rationale: At an unmarked junction any vehicle may claim priority, so approach ready to yield.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {junction_control: none, approaching_intersection: true, intersection_distance_m: 20}
      quiet:
        - {junction_control: traffic_light, approaching_intersection: true, intersection_distance_m: 20}

  - id: 75
    name: cross_traffic_not_observable_slow
    category: intersections
    condition: "(approaching_intersection or at_intersection) and not cross_traffic_observable and not (junction_control == 'traffic_light' and (light_state == 'green' or at_intersection))"
    action: {type: approach, distance: intersection_distance_m, factor: 0.5, decel_mps2: 2.0}
    severity: high
    rationale: When cross traffic at the junction ahead cannot be seen, reduce speed so a hidden vehicle can still be avoided; where the ego has green (or has entered on it) the cross traffic faces red.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: half the limit at the junction, reached by a 2 m/s^2 approach (was half the limit on the whole 50 m approach); quiet on green at a signalised junction and inside one (cross traffic has red: the rule governed a third of the moving ticks of town_21, a quarter of them at green lights)'}
    examples:
      fires:
        - {approaching_intersection: true, intersection_distance_m: 25, cross_traffic_observable: false, ego_speed_kmh: 28}
        - {approaching_intersection: true, intersection_distance_m: 25, cross_traffic_observable: false, junction_control: traffic_light, light_state: none, ego_speed_kmh: 28}
      quiet:
        - {approaching_intersection: true, intersection_distance_m: 25, cross_traffic_observable: false, junction_control: traffic_light, light_state: green, ego_speed_kmh: 28}
        - {at_intersection: true, cross_traffic_observable: false, junction_control: traffic_light, light_state: none, ego_speed_kmh: 20}
        - {approaching_intersection: true, intersection_distance_m: 25, cross_traffic_observable: true, ego_speed_kmh: 28}
        - {approaching_intersection: false, cross_traffic_observable: false, ego_speed_kmh: 28}

  - id: 76
    name: wet_junction_approach_slow
    category: intersections
    condition: "(approaching_intersection or at_intersection) and (precipitation >= 40 or wetness >= 50)"
    action: {type: speed_factor, factor: 0.6}
    severity: medium
    rationale: Braking and turning grip at a junction are reduced on a wet road.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {approaching_intersection: true, intersection_distance_m: 30, precipitation: 50}
      quiet:
        - {approaching_intersection: true, intersection_distance_m: 30, precipitation: 35, wetness: 45}

  - id: 77
    name: fog_junction_approach_slow
    category: intersections
    condition: "(approaching_intersection or at_intersection) and (fog_density_near >= 30 or visibility_m < 50)"
    action: {type: speed_factor, factor: 0.5}
    severity: high
    rationale: In fog crossing vehicles and pedestrians at a junction appear late.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: the fog within 50 m of the car (fog_density_near), not fog that starts beyond it (ClearNight and WetNight: from 75 m)'}
    examples:
      fires:
        - {at_intersection: true, fog_density_near: 40}
      quiet:
        - {at_intersection: true, fog_density_near: 25, visibility_m: 60}

  - id: 78
    name: night_junction_approach_slow
    category: intersections
    condition: "(approaching_intersection or at_intersection) and is_night"
    action: {type: speed_factor, factor: 0.7}
    severity: medium
    rationale: At night road users entering the junction from the side are harder to see.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {approaching_intersection: true, intersection_distance_m: 20, is_night: true}
      quiet:
        - {approaching_intersection: false, is_night: true}

  - id: 79
    name: give_way_crossing_vehicle_in_junction
    category: intersections
    condition: "at_intersection and crossing_vehicle_distance_m < 25 and crossing_vehicle_arrival_s < 4"
    action: {type: yield, speed_kmh: 8.0}
    severity: high
    rationale: Inside a junction give way to a vehicle crossing the path rather than racing it.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: waiting cross traffic is not crossing (arrival time, not distance)'}
    examples:
      fires:
        - {at_intersection: true, crossing_vehicle_distance_m: 18, crossing_vehicle_arrival_s: 2.5, ego_speed_kmh: 20}
      quiet:
        - {at_intersection: true, crossing_vehicle_distance_m: 30, crossing_vehicle_arrival_s: 2.5, ego_speed_kmh: 20}
        - {at_intersection: true, crossing_vehicle_distance_m: 10, crossing_vehicle_arrival_s: .inf, ego_speed_kmh: 20}

  - id: 80
    name: do_not_block_junction
    category: intersections
    condition: "approaching_intersection and intersection_distance_m < 20 and lead_distance_m > intersection_distance_m and lead_distance_m < intersection_distance_m + 15 and lead_speed_kmh < 5"
    action: {type: stop_before, distance: intersection_distance_m, margin_m: 1.5, decel_mps2: 2.5}
    severity: high
    rationale: Do not enter a junction when the queue beyond it leaves no room to clear it.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {approaching_intersection: true, intersection_distance_m: 15, lead_distance_m: 22, lead_speed_kmh: 0, ego_speed_kmh: 15}
      quiet:
        - {approaching_intersection: true, intersection_distance_m: 15, lead_distance_m: 35, lead_speed_kmh: 0, ego_speed_kmh: 15}

  - id: 84
    name: priority_road_crossing_vehicle_caution
    category: intersections
    condition: "junction_control == 'priority' and approaching_intersection and crossing_vehicle_distance_m < 25 and crossing_vehicle_arrival_s < 6.5"
    action: {type: speed_factor, factor: 0.6}
    severity: medium
    rationale: Even with priority, be ready for a crossing vehicle still driving towards the junction that fails to give way.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: waiting cross traffic is not crossing (arrival time, not distance)'}
    examples:
      fires:
        - {junction_control: priority, approaching_intersection: true, intersection_distance_m: 20, crossing_vehicle_distance_m: 20, crossing_vehicle_arrival_s: 4}
      quiet:
        - {junction_control: priority, approaching_intersection: true, intersection_distance_m: 20, crossing_vehicle_distance_m: 30, crossing_vehicle_arrival_s: 4}
        - {junction_control: priority, approaching_intersection: true, intersection_distance_m: 20, crossing_vehicle_distance_m: 12, crossing_vehicle_arrival_s: .inf}

  - id: 85
    name: pedestrians_at_junction_corners
    category: intersections
    condition: "(at_intersection or approaching_intersection and intersection_distance_m < 20) and pedestrian_near_road and pedestrian_distance_m < intersection_distance_m + 10"
    action: {type: speed_factor, factor: 0.6}
    severity: medium
    rationale: Pedestrians waiting at junction corners often cross in front of turning vehicles.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: pedestrians at the corners (within 10 m past the junction entry), the ego within 20 m of it (was any pedestrian on a sidewalk within 30 m anywhere on the 50 m approach: in a town of junctions 50 m apart, a cap on the whole drive)'}
    examples:
      fires:
        - {at_intersection: true, intersection_distance_m: 0, pedestrian_near_road: true, pedestrian_distance_m: 8}
        - {approaching_intersection: true, intersection_distance_m: 15, pedestrian_near_road: true, pedestrian_distance_m: 20}
      quiet:
        - {at_intersection: false, pedestrian_near_road: true, pedestrian_distance_m: 15}
        - {approaching_intersection: true, intersection_distance_m: 40, pedestrian_near_road: true, pedestrian_distance_m: 15}
        - {approaching_intersection: true, intersection_distance_m: 15, pedestrian_near_road: true, pedestrian_distance_m: 28}

  - id: 87
    name: wet_stop_junction_brake_early
    category: intersections
    condition: "junction_control in ['stop', 'yield'] and approaching_intersection and intersection_distance_m < 50 and (precipitation >= 40 or wetness >= 50) and ego_speed_kmh > 3"
    action: {type: stop_before, distance: intersection_distance_m, margin_m: 1.5, decel_mps2: 1.5}
    severity: critical
    rationale: On a wet road braking for a stop or give-way line must start earlier and be gentler.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {junction_control: stop, approaching_intersection: true, intersection_distance_m: 40, precipitation: 60, ego_speed_kmh: 28}
      quiet:
        - {junction_control: stop, approaching_intersection: true, intersection_distance_m: 40, precipitation: 35, wetness: 45, ego_speed_kmh: 28}
