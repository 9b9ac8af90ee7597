"""Messages that cross package boundaries: frozen dataclasses and closed vocabularies.

One tick flows ``PerceptionState -> 4 x Recommendation -> Decision -> ControlCommand``.
Every message is immutable and serialisable (:func:`to_jsonable`), so an episode trace holds
each of them whole and any decision can be explained from the trace alone.

Units and sign conventions (used everywhere in the project):

- speeds of the ego and targets in km/h (``*_kmh``), as CARLA's agents and the paper's RL
  observations (``v/50``) use them; relative speeds in m/s (``*_mps``);
- distances in metres (``*_m``); a sensor that sees nothing reports its range, never ``inf``;
- lateral: ``center_offset_m > 0`` means the ego is *left* of the lane centre (ISO 8855, y left);
  ``curvature_1pm > 0`` is a left-hand bend; ``heading_error_rad > 0`` means the ego points left
  of the lane direction; ``bearing_deg > 0`` means an object is to the left;
- steering command ``steer`` in [-1, 1], positive turns *right*, as CARLA's ``VehicleControl``.
"""

from __future__ import annotations

import dataclasses
import enum
import math
from collections.abc import Mapping
from typing import Any

from asildrive.defaults import UNKNOWN_SPEED_LIMIT_KMH
from asildrive.frozen import Label, frozen

NEAR_FOG_M = 50.0  # [m] the fog that matters lies this near the car (the sight distances the
# rules read: a walker beside the road, a crosswalk, a lead car, a light's stop line)


@enum.unique
class Asil(Label):
    """The paper's priority levels (named after ISO 26262 ASILs; no certification is implied).
    QM ("quality managed", ISO 26262's not-safety-rated level) marks the advice of a driver
    that is not the decision stack."""

    QM = "QM"
    A = "A"
    B = "B"
    C = "C"
    D = "D"

    @property
    def rank(self) -> int:
        """QM=0, A=1 ... D=4: higher is more safety-critical."""
        return _RANKS[self]


@enum.unique
class AgentName(enum.StrEnum):
    """The names of the four built-in agents. An agent's name is any string (a configured fifth
    agent brings its own), so these are strings too."""

    SAFETY = "safety"
    SITUATION = "situation"
    PLANNING = "planning"
    BEHAVIOR = "behavior"


@enum.unique
class SafeState(Label):
    """Safety agent states (paper, section 3.2): thresholds on the holistic risk."""

    NORMAL = "normal"
    DEGRADED = "degraded"
    MINIMAL_RISK = "minimal_risk"
    SAFE_STOP = "safe_stop"
    NOT_ASSESSED = "not_assessed"  # a driver without a Safety agent: ranks as the worst

    @property
    def rank(self) -> int:
        return _RANKS[self]


@enum.unique
class DrivingMode(Label):
    NORMAL = "normal"
    COMFORT = "comfort"
    CAUTIOUS = "cautious"
    DEFENSIVE = "defensive"
    MINIMAL_RISK = "minimal_risk"
    EMERGENCY = "emergency"

    @property
    def rank(self) -> int:
        """Order of restrictiveness, NORMAL lowest."""
        return _RANKS[self]


_RANKS: dict[enum.Enum, int] = {
    **{a: i for i, a in enumerate(Asil)},
    **{s: i for i, s in enumerate(SafeState)},
    **{m: i for i, m in enumerate(DrivingMode)},
}  # ranks are read on every tick: a dict, not a scan of the Enum


@enum.unique
class OddStatus(Label):
    """Situation agent classes by number of ODD violations: 0, 1, 2, 3 or more."""

    NORMAL = "normal"
    EDGE_CASE = "edge_case"
    DEGRADED = "degraded"
    OUT_OF_ODD = "out_of_odd"
    NOT_ASSESSED = "not_assessed"  # a driver without a Situation agent


@enum.unique
class TtcTier(Label):
    """The paper's TTC tiers (section 3.2): emergency < 1.5 s, warning < 3 s, caution < 5 s."""

    EMERGENCY = "emergency"
    WARNING = "warning"
    CAUTION = "caution"
    LOW = "low"


@enum.unique
class TtcSource(Label):
    """Where the Safety agent's TTC came from."""

    RELATIVE_VELOCITY = "relative_velocity"  # a tracked object ahead
    DISTANCE_RATE = "distance_rate"  # consecutive front distances
    EGO_SPEED = "ego_speed"  # nothing closing: the ego's own speed
    PATH_CONFLICT = "path_conflict"  # a mover whose path crosses the ego's


@enum.unique
class DecidedBy(Label):
    """Which step of the arbiter's cascade made the decision, or a driver that is not the stack."""

    EMERGENCY = "emergency"
    WATCHDOG = "watchdog"
    VETO = "veto"
    FUSION = "fusion"
    DRIVER = "driver"


@enum.unique
class WatchdogState(Label):
    """The watchdog after this tick's input checks (``orchestrator/watchdog.py``)."""

    OK = "ok"
    DEGRADED = "degraded"
    MINIMAL_RISK = "minimal_risk"


@enum.unique
class Outcome(Label):
    """How an episode ended (thresholds live with the world backend)."""

    COLLISION = "collision"
    OFF_ROAD = "off_road"
    GOOD_PROGRESS = "good_progress"
    COMPLETED = "completed"
    BLOCKED = "blocked"
    TIMEOUT = "timeout"
    ROUTE_DEVIATION = "route_deviation"  # a route episode: more than 30 m off the route
    ROUTE_TIMEOUT = "route_timeout"  # a route episode: the Leaderboard's route timeout


@enum.unique
class ObjectClass(Label):
    VEHICLE = "vehicle"
    PEDESTRIAN = "pedestrian"
    CYCLIST = "cyclist"
    TRAFFIC_LIGHT = "traffic_light"
    STATIC = "static"


@enum.unique
class LaneRelation(Label):
    """Where a detected object is relative to the ego's lane."""

    EGO_LANE = "ego_lane"
    LEFT_LANE = "left_lane"
    RIGHT_LANE = "right_lane"
    ONCOMING = "oncoming"
    CROSSING = "crossing"
    SIDEWALK = "sidewalk"
    UNKNOWN = "unknown"


@enum.unique
class TrafficLightState(Label):
    NONE = "none"
    RED = "red"
    YELLOW = "yellow"
    GREEN = "green"
    UNKNOWN = "unknown"


@enum.unique
class JunctionControl(Label):
    NONE = "none"
    TRAFFIC_LIGHT = "traffic_light"
    STOP = "stop"
    YIELD = "yield"
    PRIORITY = "priority"


@enum.unique
class WeatherTrend(Label):
    """Direction of the weather: WORSENING is e.g. precipitation rising (a storm rolling in)."""

    STABLE = "stable"
    WORSENING = "worsening"
    IMPROVING = "improving"


@enum.unique
class RoadType(Label):
    URBAN = "urban"
    RESIDENTIAL = "residential"
    RURAL = "rural"
    HIGHWAY = "highway"
    PARKING = "parking"


@enum.unique
class ScenarioCategory(Label):
    NOMINAL = "nominal"
    INTERSECTION = "intersection"
    ADVERSE_WEATHER = "adverse_weather"
    VULNERABLE_ROAD_USERS = "vulnerable_road_users"
    DENSE_TRAFFIC = "dense_traffic"
    SENSOR_DEGRADATION = "sensor_degradation"
    EMERGENCY = "emergency"


@enum.unique
class SensorFault(Label):
    CAMERA_DROPOUT = "camera_dropout"
    LIDAR_DROPOUT = "lidar_dropout"
    CAMERA_FROZEN = "camera_frozen"
    LIDAR_FROZEN = "lidar_frozen"
    DELAYED_DATA = "delayed_data"
    LOCALIZATION = "localization"


@enum.unique
class Turn(Label):
    """The manoeuvre at the next junction."""

    STRAIGHT = "straight"
    LEFT = "left"
    RIGHT = "right"
    LANE_FOLLOW = "lane_follow"


def _frozen(cls: type) -> type:
    return frozen(cls)


@_frozen
class DetectedObject:
    """One perceived road user or obstacle."""

    kind: ObjectClass
    confidence: float  # [0, 1]
    distance_m: float  # range from the ego's front bumper
    closing_speed_mps: float  # > 0 when the gap shrinks
    bearing_deg: float  # 0 ahead, > 0 left
    lane: LaneRelation = LaneRelation.UNKNOWN
    on_crosswalk: bool = False
    speed_mps: float = 0.0  # the object's own speed over ground
    heading_deg: float | None = None  # its direction of travel relative to the ego's, > 0
    # left; None when unknown (standing, or no track yet)


@_frozen
class LaneGeometry:
    center_offset_m: float = 0.0
    curvature_1pm: float = 0.0
    heading_error_rad: float = 0.0
    lane_width_m: float = 3.5
    is_curve: bool = False
    confidence: float = 1.0


@_frozen
class JunctionExit:
    """One way out of the next junction, for the Planning agent's turn choice."""

    turn: Turn
    free_length_m: float  # drivable length behind the exit before the next junction


@_frozen
class IntersectionInfo:
    at_intersection: bool = False
    approaching: bool = False
    distance_m: float = 100.0  # to the junction entry (stop line)
    control: JunctionControl = JunctionControl.NONE
    crosswalk_ahead: bool = False
    crosswalk_distance_m: float = 100.0  # from the front bumper to the crosswalk's near edge
    exits: tuple[JunctionExit, ...] = ()


@_frozen
class TrafficLightInfo:
    state: TrafficLightState = TrafficLightState.NONE
    distance_m: float = 100.0  # to the stop line of the light governing the ego


@_frozen
class Environment:
    weather_preset: str = "ClearNoon"
    precipitation: float = 0.0  # [0, 100] as CARLA's WeatherParameters
    fog_density: float = 0.0  # [0, 100]
    wetness: float = 0.0  # [0, 100]
    cloudiness: float = 0.0  # [0, 100]
    sun_altitude_deg: float = 60.0  # [-90, 90]
    is_night: bool = False
    trend: WeatherTrend = WeatherTrend.STABLE
    fog_distance_m: float = 0.0  # [m] where the fog starts (CARLA's fog_distance)

    @property
    def fog_density_near(self) -> float:
        """The fog within ``NEAR_FOG_M`` of the car: ``fog_density`` x the share of those metres
        inside the fog (CARLA's night presets ClearNight and WetNight have density 60 from
        75 m on: none near the car); a start not finite: all of them (the worst, as the input
        checks read it)."""
        d = self.fog_distance_m
        share = min(max(1.0 - d / NEAR_FOG_M, 0.0), 1.0) if math.isfinite(d) else 1.0
        return self.fog_density * share


@_frozen
class Visibility:
    range_m: float = 100.0
    cross_traffic_observable: bool = True


@_frozen
class RoadInfo:
    road_type: RoadType = RoadType.URBAN
    speed_limit_kmh: float = UNKNOWN_SPEED_LIMIT_KMH
    traffic_density: float = 0.2  # [0, 1]: 0 empty, 1 jammed
    scenario: ScenarioCategory = ScenarioCategory.NOMINAL


@_frozen
class SensorHealth:
    faults: tuple[SensorFault, ...] = ()
    perception_limitation: float = 0.0  # [0, 1], L_perception of the holistic risk

    @property
    def fault_count(self) -> int:
        return len(self.faults)


@_frozen
class PerceptionState:
    """Everything the agents know about one instant (the perception layer's one output)."""

    timestamp_s: float = 0.0
    ego_speed_kmh: float = 0.0
    objects: tuple[DetectedObject, ...] = ()
    front_distance_m: float = 100.0
    front_left_distance_m: float = 100.0
    front_right_distance_m: float = 100.0
    lane: LaneGeometry = dataclasses.field(default_factory=LaneGeometry)
    intersection: IntersectionInfo = dataclasses.field(default_factory=IntersectionInfo)
    traffic_light: TrafficLightInfo = dataclasses.field(default_factory=TrafficLightInfo)
    environment: Environment = dataclasses.field(default_factory=Environment)
    visibility: Visibility = dataclasses.field(default_factory=Visibility)
    road: RoadInfo = dataclasses.field(default_factory=RoadInfo)
    sensors: SensorHealth = dataclasses.field(default_factory=SensorHealth)
    # the planned path ahead, in the ego frame from the front bumper (x forward, y left) [m];
    # empty: unknown, the lane's arc stands for it (``asildrive.corridor``)
    path: tuple[tuple[float, float], ...] = ()


@_frozen
class Recommendation:
    """One agent's advice for this tick, with its confidence and reasoning trace."""

    agent: str  # the agent's name (AgentName for the built-in four)
    asil: Asil
    target_speed_kmh: float
    steering_offset_m: float = 0.0  # lateral offset from the lane centre to aim at, > 0 left
    stop: bool = False
    mode: DrivingMode = DrivingMode.NORMAL
    confidence: float = 1.0  # c_i of the fusion, [0, 1]
    reasoning: tuple[str, ...] = ()
    turn: Turn | None = None  # only the Planning agent decides turns
    speed_cap_kmh: float | None = None  # a hard upper bound fusion may not exceed (a physical
    # limit: the gap to the lead); None: none
    metrics: Mapping[str, Any] = dataclasses.field(default_factory=dict)  # read-only by convention


@_frozen
class AgentWeight:
    """One term of the fusion ``w_i = w_base,i * m_ASIL,i * c_i * b_conflict,i``."""

    agent: str
    base: float
    asil_multiplier: float
    confidence: float
    conflict_bonus: float
    weight: float
    share: float  # weight / sum of weights


@_frozen
class Veto:
    agent: str
    asil: Asil
    confidence: float
    reason: str


@_frozen
class Decision:
    """The orchestrator's output: what to do and the whole explanation of why."""

    tick: int
    timestamp_s: float
    target_speed_kmh: float
    steering_offset_m: float
    stop: bool
    mode: DrivingMode
    turn: Turn
    safe_state: SafeState
    odd_status: OddStatus
    decided_by: DecidedBy
    emergency: tuple[str, ...] = ()
    stop_distance_m: float | None = None  # [m] a stop stands still within this (the nearest
    # stop line or obstacle ahead); None: no point ahead, a comfortable stop
    veto: Veto | None = None
    failed_agents: tuple[str, ...] = ()  # agents that raised, gave non-finite advice or did
    # not answer in time this tick (their advice is left out of fusion)
    recommendations: tuple[Recommendation, ...] = ()
    weights: tuple[AgentWeight, ...] = ()
    conflicts: tuple[str, ...] = ()
    triggered_rules: tuple[int, ...] = ()
    governing_rule: int | None = None
    watchdog: WatchdogState = WatchdogState.OK
    input_problems: tuple[str, ...] = ()
    latency_ms: float = 0.0  # timing field: excluded from determinism comparisons
    deadline_overrun: bool = False  # timing field
    overruns_total: int = 0  # timing field


@_frozen
class ControlCommand:
    """Actuator command as CARLA's VehicleControl: throttle, brake in [0, 1], steer in [-1, 1]."""

    throttle: float = 0.0
    brake: float = 0.0
    steer: float = 0.0
    source: str = "pid"
    notes: tuple[str, ...] = ()

    def is_valid(self) -> bool:
        values = (self.throttle, self.brake, self.steer)
        return (
            all(math.isfinite(v) for v in values)
            and 0.0 <= self.throttle <= 1.0
            and 0.0 <= self.brake <= 1.0
            and -1.0 <= self.steer <= 1.0
        )


@_frozen
class RouteTurn:
    """One junction of the route ahead: the manoeuvre there and how far away it is."""

    turn: Turn
    distance_m: float  # [m] along the route from the ego to the junction's entry


@_frozen
class RouteView:
    """What a driver needs to follow its route: the remaining junction turns, nearest first,
    and the planned path ahead in the map frame (x east, y north, metres), at least 50 m where
    the route is that long, and ``pose``: where the ego is on it (its centre x, y and yaw in
    the same frame: the localisation a path follower needs). On a route (the benchmark) the
    turns are the route's next junctions; while roaming, the roaming route's known one."""

    turns: tuple[RouteTurn, ...] = ()
    path: tuple[tuple[float, float], ...] = ()
    pose: tuple[float, float, float] | None = None  # x [m], y [m], yaw [rad], map frame


TIMING_FIELDS = frozenset({"latency_ms", "deadline_overrun", "overruns_total"})


def to_jsonable(value: Any) -> Any:
    """Plain JSON data for a message (Enums by value, non-finite floats as strings; private
    ``_fields`` left out, as orjson does)."""
    if isinstance(value, enum.Enum):
        return value.value
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {
            f.name: to_jsonable(getattr(value, f.name))
            for f in dataclasses.fields(value)
            if not f.name.startswith("_")
        }
    if isinstance(value, Mapping):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if isinstance(value, (tuple, list, frozenset, set)):
        return [to_jsonable(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    return value
