name: pedestrian_crosswalk
description: A pedestrian steps onto the crosswalk ahead as the ego approaches; it must stop.
weather: ClearNoon
traffic: {vehicles: 10, pedestrians: 10, cyclists: 0, parked: 2}
ego: {speed_kmh: 25}
steps: 400
hazard: {kind: pedestrian_crossing, trigger_m: 30}
category: vulnerable_road_users
