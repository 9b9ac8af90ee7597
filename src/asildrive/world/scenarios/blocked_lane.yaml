name: blocked_lane
description: Roadworks barriers block the ego's lane ahead at dusk; it must stop short of them.
weather: WetSunset
traffic: {vehicles: 10, pedestrians: 15, cyclists: 0, parked: 2}
ego: {speed_kmh: 25}
steps: 400
hazard: {kind: blocked_lane, gap_m: 45}
category: adverse_weather  # a wet road at dusk (what scenario import reads from the content)
