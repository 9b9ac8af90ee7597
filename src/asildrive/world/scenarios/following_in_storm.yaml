name: following_in_storm
description: Following close behind a lead as a storm rolls in over moderate rain (rules 156 and 93).
weather: MidRainyNoon
storm: {to: HardRainNoon, start_s: 0, duration_s: 20}
traffic: {vehicles: 15, pedestrians: 10, cyclists: 0, parked: 2}
ego: {speed_kmh: 25}
steps: 500
hazard: {kind: close_lead, gap_m: 9}
category: adverse_weather
