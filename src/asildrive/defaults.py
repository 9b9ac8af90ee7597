"""The numbers several layers share, each defined once (SI units unless the name says otherwise).

The tick and the episode length are the paper's 20 Hz deadline and our 30 s episodes; the
unknown-limit default is what every agent assumes where no speed limit is known (urban, as
CARLA's towns); the ego's size is the box of CARLA's ``vehicle.tesla.model3`` class.
"""

from __future__ import annotations

TICK_S = 0.05  # [s] one tick at 20 Hz, the paper's fixed deadline (section 1)
EPISODE_TICKS = 600  # ticks of a default episode: 30 s
UNKNOWN_SPEED_LIMIT_KMH = 30.0  # [km/h] assumed where the speed limit is unknown
EGO_LENGTH_M = 4.7  # [m] Tesla Model 3 class car, as CARLA's vehicle.tesla.model3
EGO_WIDTH_M = 2.1  # [m] with mirrors
