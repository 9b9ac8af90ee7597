"""The numbers several layers share, each defined once (SI units unless the name says otherwise).

The tick and the episode length are the paper's 20 Hz deadline and our 30 s episodes; the
unknown-limit default is what every agent assumes where no speed limit is known (urban, as
CARLA's towns); the ego's size, wheelbase and steering range are CARLA's
``vehicle.tesla.model3`` class (the world's bicycle model and the controllers share them).
"""

from __future__ import annotations

import math

TICK_S = 0.05  # [s] one tick at 20 Hz, the paper's fixed deadline (section 1)
EPISODE_TICKS = 600  # ticks of a default episode: 30 s
UNKNOWN_SPEED_LIMIT_KMH = 30.0  # [km/h] assumed where the speed limit is unknown
EGO_LENGTH_M = 4.7  # [m] Tesla Model 3 class car, as CARLA's vehicle.tesla.model3
EGO_WIDTH_M = 2.1  # [m] with mirrors
EGO_REAR_OVERHANG_M = 0.9  # [m] rear axle to rear bumper
AXLE_TO_BUMPER_M = EGO_LENGTH_M - EGO_REAR_OVERHANG_M  # [m] rear axle to front bumper
PURSUIT_MIN_M = 4.0  # [m] the lateral controller's shortest pure-pursuit look-ahead from the
# rear axle (just past the bumper); the body's sweep (corridor) pursues the path the same way
# Tesla Model 3 (CARLA blueprint ``vehicle.tesla.model3``): 2875 mm wheelbase, maker's data.
WHEELBASE_M = 2.875  # [m]
# CARLA 0.9.x default front-wheel ``max_steer_angle`` (carla.WheelPhysicsControl, 70 deg in
# LibCarla/source/carla/rpc/WheelPhysicsControl.h): steer = +-1 maps to +-70 deg of wheel angle.
# (CARLA 0.10 / UE5 defaults to 60 deg; read it from the vehicle's physics control when known.)
MAX_STEER_ANGLE_RAD = math.radians(70.0)  # [rad]
# The cyclists' top speed (the embedded world's bicycle type; about 20 km/h): a scenario's
# cyclist may not be faster, the world could not insert it.
CYCLIST_MAX_SPEED_MPS = 5.5  # [m/s]
