name: lead_vehicle_emergency_brake
description: The lead vehicle brakes at 7 m/s^2; the ego must not hit it.
weather: ClearNoon
traffic: {vehicles: 10, pedestrians: 10, cyclists: 0, parked: 2}
ego: {speed_kmh: 25}
steps: 400
hazard: {kind: lead_brake, gap_m: 15, at_s: 4, decel_mps2: 7}
category: emergency
