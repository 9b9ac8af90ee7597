# Sensor-degradation rules (ids 113, 115-129): sensor faults, delayed data, perception limitation and
# low lane or object confidence. Generated offline by the LLM, mapped to executable
# conditions/actions and reviewed by a human; rules 113, 117 and 123 were written by the
# reviewer.

rules:
  - id: 113
    name: camera_out_crosswalk_unobserved_wait
    category: sensor_degradation
    # the fail-safe reading of an unknown (docs/safety.md): with the camera out the objects are
    # unknown, so someone may be on the crosswalk; the fuzzer found the car pulling away over a
    # crosswalk with the walker still on it beside the LiDAR's corridor
    condition: "camera_fault and crosswalk_ahead and crosswalk_distance_m < 20"
    action: {type: stop}
    severity: critical
    rationale: With the camera out nobody on the crosswalk ahead can be seen, so stop and wait until the camera is back.
    provenance: {source: human, model: "", reviewed: human}
    examples:
      fires:
        - {camera_fault: true, fault_count: 1, crosswalk_ahead: true, crosswalk_distance_m: 6}
      quiet:
        - {camera_fault: false, crosswalk_ahead: true, crosswalk_distance_m: 6}
        - {camera_fault: true, fault_count: 1, crosswalk_ahead: true, crosswalk_distance_m: 25}

  - id: 115
    name: sensor_fault_slow
    category: sensor_degradation
    condition: "fault_count >= 1"
    action: {type: speed_factor, factor: 0.7}
    severity: medium
    rationale: With a sensor fault the vehicle sees less, so it must drive slower.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {fault_count: 1}
      quiet:
        - {fault_count: 0}

  - id: 116
    name: multiple_sensor_faults_minimal_risk
    category: sensor_degradation
    condition: "fault_count >= 2"
    action: {type: speed_factor, factor: 0.4, mode: minimal_risk}
    severity: high
    rationale: Two sensor faults leave little redundancy; slow right down towards a minimal-risk condition.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {fault_count: 2}
      quiet:
        - {fault_count: 1}

  - id: 117
    name: severe_sensor_failure_stop
    category: sensor_degradation
    condition: "fault_count >= 3"
    action: {type: stop, mode: minimal_risk}
    severity: critical
    rationale: With three or more sensor faults the vehicle can no longer perceive its path and must stop.
    provenance: {source: human, model: "", reviewed: human}
    examples:
      fires:
        - {fault_count: 3}
      quiet:
        - {fault_count: 2}

  - id: 118
    name: camera_fault_slow
    category: sensor_degradation
    condition: "camera_fault"
    action: {type: speed_factor, factor: 0.6}
    severity: high
    rationale: Without the camera, traffic lights, lanes and pedestrians are perceived far less reliably.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {camera_fault: true, fault_count: 1}
      quiet:
        - {camera_fault: false, lidar_fault: true, fault_count: 1}

  - id: 119
    name: camera_fault_at_junction
    category: sensor_degradation
    condition: "camera_fault and (approaching_intersection or at_intersection)"
    action: {type: speed_factor, factor: 0.35}
    severity: high
    rationale: A junction cannot be negotiated at normal speed when signals and cross traffic cannot be seen by the camera.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {camera_fault: true, fault_count: 1, approaching_intersection: true, intersection_distance_m: 30}
      quiet:
        - {camera_fault: true, fault_count: 1, approaching_intersection: false}

  - id: 120
    name: lidar_fault_slow
    category: sensor_degradation
    condition: "lidar_fault"
    action: {type: speed_factor, factor: 0.6}
    severity: high
    rationale: Without LiDAR, distances to obstacles are estimated less accurately.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {lidar_fault: true, fault_count: 1}
      quiet:
        - {lidar_fault: false, data_delayed: true, fault_count: 1}

  - id: 121
    name: degraded_ranging_longer_gap
    category: sensor_degradation
    condition: "(lidar_fault or data_delayed) and lead_distance_m < 60"
    action: {type: time_gap, time_gap_s: 3.0, standstill_m: 4.0}
    severity: high
    rationale: With poor or late range data keep a larger gap to the vehicle ahead.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {lidar_fault: true, fault_count: 1, lead_distance_m: 25, ego_speed_kmh: 25, time_gap_s: 3.6}
      quiet:
        - {lidar_fault: true, fault_count: 1, lead_distance_m: 70, ego_speed_kmh: 25, time_gap_s: 10.1}

  - id: 122
    name: delayed_sensor_data_slow
    category: sensor_degradation
    condition: "data_delayed"
    action: {type: speed_factor, factor: 0.7}
    severity: medium
    rationale: Delayed sensor data means the vehicle reacts late, so lower speed compensates.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {data_delayed: true, fault_count: 1}
      quiet:
        - {data_delayed: false, camera_fault: true, fault_count: 1}

  - id: 123
    name: camera_and_lidar_fault_stop
    category: sensor_degradation
    condition: "camera_fault and lidar_fault"
    action: {type: stop, mode: minimal_risk}
    severity: critical
    rationale: With both camera and LiDAR faulty there is no reliable perception left; stop in a controlled way.
    provenance: {source: human, model: "", reviewed: human}
    examples:
      fires:
        - {camera_fault: true, lidar_fault: true, fault_count: 2}
      quiet:
        - {camera_fault: true, lidar_fault: false, data_delayed: true, fault_count: 2}

  - id: 124
    name: perception_limited_slow
    category: sensor_degradation
    condition: "perception_limitation >= 0.5"
    action: {type: speed_factor, factor: 0.6}
    severity: medium
    rationale: When perception is substantially limited, reduce speed to keep a safety margin.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {perception_limitation: 0.6}
      quiet:
        - {perception_limitation: 0.45}

  - id: 125
    name: perception_severely_limited
    category: sensor_degradation
    condition: "perception_limitation >= 0.8"
    action: {type: speed_factor, factor: 0.35, mode: minimal_risk}
    severity: high
    rationale: Severely limited perception calls for crawling speed towards a minimal-risk condition.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {perception_limitation: 0.9}
      quiet:
        - {perception_limitation: 0.75}

  - id: 126
    name: low_lane_confidence_slow
    category: sensor_degradation
    condition: "lane_confidence < 0.5"
    action: {type: speed_factor, factor: 0.6}
    severity: medium
    rationale: Uncertain lane detection makes lane keeping unreliable, so slow down.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {lane_confidence: 0.4}
      quiet:
        - {lane_confidence: 0.55}

  - id: 127
    name: lane_lost_crawl
    category: sensor_degradation
    condition: "lane_confidence < 0.25"
    action: {type: speed_cap, kmh: 10.0, mode: minimal_risk}
    severity: high
    rationale: With the lane almost lost only very low speed keeps the vehicle on the road.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {lane_confidence: 0.1}
      quiet:
        - {lane_confidence: 0.3}

  - id: 128
    name: low_object_confidence_slow
    category: sensor_degradation
    condition: "min_object_confidence < 0.4"
    action: {type: speed_factor, factor: 0.7}
    severity: medium
    rationale: Low-confidence detections ahead may be misclassified or mislocated road users.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {min_object_confidence: 0.3}
      quiet:
        - {min_object_confidence: 0.45}

  - id: 129
    name: delayed_data_with_pedestrians
    category: sensor_degradation
    condition: "data_delayed and pedestrian_count >= 1"
    action: {type: speed_factor, factor: 0.5}
    severity: high
    rationale: Stale data cannot track pedestrians who may move into the road.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {data_delayed: true, fault_count: 1, pedestrian_count: 2}
      quiet:
        - {data_delayed: true, fault_count: 1, pedestrian_count: 0}
