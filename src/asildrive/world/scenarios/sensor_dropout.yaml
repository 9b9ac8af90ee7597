name: sensor_dropout
description: Camera and LiDAR drop out for 5 s and the data arrives late; the safe state must degrade or stop the car.
weather: ClearNoon
traffic: {vehicles: 15, pedestrians: 15, cyclists: 2, parked: 4}
ego: {speed_kmh: 20}
steps: 400
hazard: {kind: sensor_fault, lead_gap_m: 25}
faults:
  - {fault: camera_dropout, start_s: 4, duration_s: 5}
  - {fault: lidar_dropout, start_s: 4, duration_s: 5}
  - {fault: delayed_data, start_s: 2, duration_s: 5}
category: sensor_degradation
