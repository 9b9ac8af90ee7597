# A pedestrian on the crosswalk 14 m ahead.
- timestamp_s: 0.0
  ego_speed_kmh: 25.0
  objects:
    - {kind: pedestrian, confidence: 0.9, distance_m: 14.0, closing_speed_mps: 6.9, bearing_deg: 3,
       lane: crossing, on_crosswalk: true, speed_mps: 1.3}
  intersection: {crosswalk_ahead: true, crosswalk_distance_m: 13.0}
