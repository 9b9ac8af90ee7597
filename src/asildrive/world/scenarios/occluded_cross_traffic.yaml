name: occluded_cross_traffic
description: Buildings hide the cross traffic of the junction ahead (rule 75).
weather: ClearNoon
traffic: {vehicles: 25, pedestrians: 15, cyclists: 2, parked: 6}
ego: {speed_kmh: 25}
steps: 400
hazard: {kind: occluded_junction}
category: intersection
