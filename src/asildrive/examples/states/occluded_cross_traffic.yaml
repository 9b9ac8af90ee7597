# Paper, figure 3(b): rule 75, speed reduction when cross traffic cannot be observed.
- timestamp_s: 0.0
  ego_speed_kmh: 27.0
  intersection: {approaching: true, distance_m: 18, control: priority,
                 exits: [{turn: straight, free_length_m: 90}, {turn: left, free_length_m: 60}]}
  visibility: {range_m: 100, cross_traffic_observable: false}
  road: {scenario: intersection}
