"""Every CARLA name the backend uses on the client's objects, by class: a test checks each
against the real 0.9.16 wheel (``carla.<Class>.<name>``), so an API mismatch fails here, not on a
user's server. Module-level names (``carla.Transform``, ``carla.LaneType.Driving``) the test
reads from the backend's source itself."""

from __future__ import annotations

from asildrive.world.carla.convert import WEATHER_FIELDS

USED: dict[str, tuple[str, ...]] = {
    "Client": (
        "set_timeout",
        "get_server_version",
        "get_world",
        "load_world",
        "get_trafficmanager",
        "apply_batch_sync",
    ),
    "World": (
        "get_settings",
        "apply_settings",
        "get_map",
        "set_pedestrians_seed",
        "try_spawn_actor",
        "tick",
        "set_weather",
        "get_blueprint_library",
        "get_actors",
        "get_random_location_from_navigation",
        "get_traffic_light_from_opendrive_id",
        "reset_all_traffic_lights",
    ),
    "WorldSettings": ("synchronous_mode", "fixed_delta_seconds"),
    "TrafficManager": (
        "set_synchronous_mode",
        "set_random_device_seed",
        "get_port",
        "set_desired_speed",
        "set_path",
        "auto_lane_change",
    ),
    "BlueprintLibrary": ("find", "filter"),
    "ActorBlueprint": ("set_attribute", "has_attribute", "get_attribute", "id"),
    "ActorAttribute": ("as_int",),
    "ActorList": ("filter",),
    "Actor": (
        "id",
        "type_id",
        "attributes",
        "destroy",
        "get_transform",
        "get_velocity",
        "bounding_box",
    ),
    "Vehicle": ("apply_control", "set_autopilot", "get_control", "get_traffic_light"),
    "Walker": ("get_transform", "apply_control"),
    "WalkerControl": ("direction", "speed"),
    "WalkerAIController": ("start", "stop", "go_to_location", "set_max_speed"),
    "Sensor": ("listen", "stop"),
    "TrafficLight": (
        "get_state",
        "get_opendrive_id",
        "get_transform",
        "get_stop_waypoints",
        "set_state",
        "freeze",
    ),
    "Map": (
        "name",
        "generate_waypoints",
        "get_waypoint",
        "get_waypoint_xodr",
        "get_topology",
        "get_all_landmarks_of_type",
        "get_crosswalks",
        "get_spawn_points",
        "to_opendrive",
    ),
    "Waypoint": (
        "road_id",
        "section_id",
        "lane_id",
        "s",
        "lane_width",
        "lane_type",
        "is_junction",
        "junction_id",
        "transform",
        "next",
        "previous",
        "get_junction",
    ),
    "Junction": ("id", "bounding_box", "get_waypoints"),
    "Landmark": ("id", "road_id", "s", "get_lane_validities"),
    "BoundingBox": ("location", "extent"),
    "Transform": ("location", "rotation"),
    "Location": ("x", "y", "z", "distance"),
    "Rotation": ("yaw", "pitch", "roll"),
    "Vector3D": ("x", "y", "z"),
    "VehicleControl": ("throttle", "steer", "brake", "hand_brake"),
    "WeatherParameters": WEATHER_FIELDS,
    "Image": ("raw_data", "width", "height", "frame"),
    "SensorData": ("frame",),
    "LidarMeasurement": ("raw_data", "frame"),
    "CollisionEvent": ("other_actor", "frame"),
    "LaneInvasionEvent": ("crossed_lane_markings", "frame"),
    "LaneMarking": ("type",),
    "TrafficLightState": ("Red", "Yellow", "Green", "Off", "Unknown"),
    "LaneType": ("Driving", "Sidewalk"),
}
BLUEPRINTS = (
    "vehicle.lincoln.mkz_2020",  # the ego, as the Leaderboard's hero
    "vehicle.tesla.model3",  # a hazard's lead
    "vehicle.diamondback.century",  # a hazard's cyclist
    "walker.pedestrian.0001",  # a hazard's walker
    "static.prop.streetbarrier",  # roadworks
    "sensor.camera.rgb",
    "sensor.lidar.ray_cast",
    "sensor.other.collision",
    "sensor.other.lane_invasion",
    "controller.ai.walker",
)
