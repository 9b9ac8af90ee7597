# Following-distance rules (ids 150-161): emergency stops when following too close, time-gap
# keeping, and larger gaps in rain, fog and at night. Generated offline by the LLM, mapped to
# executable conditions/actions and reviewed by a human; rule 150 was written by the reviewer.
# time_gap_s is the lead distance over the ego speed (inf: no lead or ego standing).

rules:
  - id: 150
    name: lead_very_close_emergency_stop
    category: following_distance
    condition: "lead_distance_m < 3 and ego_speed_kmh > 2"
    action: {type: emergency_stop}
    severity: critical
    rationale: A vehicle less than 3 m ahead while moving means a collision is imminent.
    provenance: {source: human, model: "", reviewed: human}
    examples:
      fires:
        - {lead_distance_m: 2.5, ego_speed_kmh: 8, time_gap_s: 1.1}
      quiet:
        - {lead_distance_m: 3.5, ego_speed_kmh: 8, time_gap_s: 1.6}

  - id: 151
    name: time_to_collision_critical
    category: following_distance
    condition: "ttc_s < 1.5"
    action: {type: emergency_stop}
    severity: critical
    rationale: A time to collision under 1.5 s leaves only emergency braking.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {lead_distance_m: 10, lead_closing_speed_mps: 8, ttc_s: 1.25, ego_speed_kmh: 30, time_gap_s: 1.2}
      quiet:
        - {lead_distance_m: 14, lead_closing_speed_mps: 8, ttc_s: 1.75, ego_speed_kmh: 30, time_gap_s: 1.7}

  - id: 152
    name: time_gap_critical_emergency_stop
    category: following_distance
    condition: "time_gap_s < 0.6 and ego_speed_kmh > 10"
    action: {type: emergency_stop}
    severity: critical
    rationale: Following at under 0.6 s leaves no time to react if the lead brakes.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {lead_distance_m: 4, ego_speed_kmh: 28, time_gap_s: 0.5}
      quiet:
        - {lead_distance_m: 6, ego_speed_kmh: 28, time_gap_s: 0.77}

  - id: 153
    name: very_short_gap_drop_back
    category: following_distance
    condition: "time_gap_s < 1.0"
    action: {type: time_gap, time_gap_s: 2.5, standstill_m: 4.0}
    severity: high
    rationale: A gap under one second is tailgating; drop back well behind the lead.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {lead_distance_m: 7, ego_speed_kmh: 28, time_gap_s: 0.9}
      quiet:
        - {lead_distance_m: 9, ego_speed_kmh: 28, time_gap_s: 1.16}

  - id: 154
    name: closing_fast_brake
    category: following_distance
    condition: "ttc_s < 3.0"
    action: {type: stop_before, distance: lead_distance_m, margin_m: 4.0, decel_mps2: 3.5}
    severity: critical
    rationale: Closing fast on the vehicle ahead requires braking now to stop short of it.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {lead_distance_m: 20, lead_closing_speed_mps: 8, ttc_s: 2.5, ego_speed_kmh: 30, time_gap_s: 2.4}
      quiet:
        - {lead_distance_m: 26, lead_closing_speed_mps: 8, ttc_s: 3.25, ego_speed_kmh: 30, time_gap_s: 3.1}

  - id: 155
    name: rain_following_larger_gap
    category: following_distance
    condition: "lead_distance_m < 60 and (precipitation >= 40 or wetness >= 50)"
    action: {type: time_gap, time_gap_s: 3.0, standstill_m: 4.0}
    severity: medium
    rationale: In rain braking distances grow, so the gap to the vehicle ahead must grow too.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {lead_distance_m: 20, ego_speed_kmh: 28, time_gap_s: 2.6, precipitation: 60}
      quiet:
        - {lead_distance_m: 20, ego_speed_kmh: 28, time_gap_s: 2.6, precipitation: 35, wetness: 45}

  - id: 156
    name: short_following_distance_slow_down
    category: following_distance
    condition: "time_gap_s < 1.8"
    action: {type: time_gap, time_gap_s: 2.0, standstill_m: 4.0}
    severity: high
    rationale: The following distance is too short to react if the lead brakes, so slow down to restore a two-second gap.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {lead_distance_m: 12, ego_speed_kmh: 28, time_gap_s: 1.5}
      quiet:
        - {lead_distance_m: 16, ego_speed_kmh: 28, time_gap_s: 2.06}

  - id: 157
    name: fog_following_larger_gap
    category: following_distance
    condition: "lead_distance_m < 60 and (fog_density_near >= 40 or visibility_m < 50)"
    action: {type: time_gap, time_gap_s: 3.0, standstill_m: 4.0}
    severity: medium
    rationale: In fog the lead's brake lights are seen late, so keep a longer gap.
    provenance: {source: llm, model: claude-sonnet, reviewed: human, revised: 'issue 16: the fog within 50 m of the car (fog_density_near), not fog that starts beyond it (ClearNight and WetNight: from 75 m)'}
    examples:
      fires:
        - {lead_distance_m: 25, ego_speed_kmh: 25, time_gap_s: 3.6, fog_density_near: 50}
      quiet:
        - {lead_distance_m: 25, ego_speed_kmh: 25, time_gap_s: 3.6, fog_density_near: 35, visibility_m: 60}

  - id: 158
    name: night_following_larger_gap
    category: following_distance
    condition: "lead_distance_m < 50 and is_night"
    action: {type: time_gap, time_gap_s: 2.5, standstill_m: 4.0}
    severity: medium
    rationale: At night distances are harder to judge, so keep a longer gap to the vehicle ahead.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {lead_distance_m: 30, ego_speed_kmh: 25, time_gap_s: 4.3, is_night: true}
      quiet:
        - {lead_distance_m: 55, ego_speed_kmh: 25, time_gap_s: 7.9, is_night: true}

  - id: 159
    name: lead_braking_hard_drop_back
    category: following_distance
    condition: "lead_closing_speed_mps > 4 and lead_distance_m < 40"
    action: {type: time_gap, time_gap_s: 3.0, standstill_m: 4.0}
    severity: high
    rationale: A lead that slows sharply may be braking for a hazard the ego cannot see yet.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {lead_distance_m: 30, lead_closing_speed_mps: 5, ttc_s: 6, ego_speed_kmh: 30, time_gap_s: 3.6}
      quiet:
        - {lead_distance_m: 30, lead_closing_speed_mps: 3, ttc_s: 10, ego_speed_kmh: 30, time_gap_s: 3.6}

  - id: 161
    name: stopped_lead_close_stop
    category: following_distance
    condition: "lead_distance_m < 6 and lead_speed_kmh < 3 and ego_speed_kmh > 3"
    action: {type: stop}
    severity: critical
    rationale: Creeping up on a stopped vehicle closer than 6 m must end in a stop.
    provenance: {source: llm, model: claude-sonnet, reviewed: human}
    examples:
      fires:
        - {lead_distance_m: 5, lead_speed_kmh: 0, ego_speed_kmh: 6, time_gap_s: 3.0}
      quiet:
        - {lead_distance_m: 7, lead_speed_kmh: 0, ego_speed_kmh: 6, time_gap_s: 4.2}
