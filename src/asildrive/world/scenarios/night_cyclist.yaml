name: night_cyclist
description: A cyclist rides ahead in the ego's lane at night.
weather: ClearNight
traffic: {vehicles: 10, pedestrians: 10, cyclists: 0, parked: 2}
ego: {speed_kmh: 20}
steps: 500
hazard: {kind: cyclist_ahead, gap_m: 25, speed_mps: 4}
category: vulnerable_road_users
