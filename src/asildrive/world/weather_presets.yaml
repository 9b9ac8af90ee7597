# CARLA's built-in weather presets (carla.WeatherParameters.<Name>), by their exact names.
#
# Source: carla-simulator/carla, LibCarla/source/carla/rpc/WeatherParameters.cpp
# (0.9.13 and 0.9.14; 0.9.15 has the same values plus a dust_storm column and a DustStorm
# preset, which we leave out). Copied column by column; CARLA's fog_falloff and scattering
# columns are not modelled here. Units as CARLA: cloudiness, precipitation,
# precipitation_deposits, wind_intensity, fog_density, wetness in [0, 100]; sun angles in
# degrees (CARLA's azimuth of -1 is kept as is); fog_distance in metres (where fog starts).
#
# Note: CARLA's `wetness` only drives the camera's wet-look shader, so it is 0 in the Noon and
# Sunset rain presets; the road-water of those presets is in precipitation_deposits.

presets:
  ClearNoon:
    cloudiness: 5.0
    precipitation: 0.0
    precipitation_deposits: 0.0
    wind_intensity: 10.0
    sun_azimuth_angle: -1.0
    sun_altitude_angle: 45.0
    fog_density: 2.0
    fog_distance: 0.75
    wetness: 0.0
  CloudyNoon:
    cloudiness: 60.0
    precipitation: 0.0
    precipitation_deposits: 0.0
    wind_intensity: 10.0
    sun_azimuth_angle: -1.0
    sun_altitude_angle: 45.0
    fog_density: 3.0
    fog_distance: 0.75
    wetness: 0.0
  WetNoon:
    cloudiness: 5.0
    precipitation: 0.0
    precipitation_deposits: 50.0
    wind_intensity: 10.0
    sun_azimuth_angle: -1.0
    sun_altitude_angle: 45.0
    fog_density: 3.0
    fog_distance: 0.75
    wetness: 0.0
  WetCloudyNoon:
    cloudiness: 60.0
    precipitation: 0.0
    precipitation_deposits: 50.0
    wind_intensity: 10.0
    sun_azimuth_angle: -1.0
    sun_altitude_angle: 45.0
    fog_density: 3.0
    fog_distance: 0.75
    wetness: 0.0
  MidRainyNoon:
    cloudiness: 60.0
    precipitation: 60.0
    precipitation_deposits: 60.0
    wind_intensity: 60.0
    sun_azimuth_angle: -1.0
    sun_altitude_angle: 45.0
    fog_density: 3.0
    fog_distance: 0.75
    wetness: 0.0
  HardRainNoon:
    cloudiness: 100.0
    precipitation: 100.0
    precipitation_deposits: 90.0
    wind_intensity: 100.0
    sun_azimuth_angle: -1.0
    sun_altitude_angle: 45.0
    fog_density: 7.0
    fog_distance: 0.75
    wetness: 0.0
  SoftRainNoon:
    cloudiness: 20.0
    precipitation: 30.0
    precipitation_deposits: 50.0
    wind_intensity: 30.0
    sun_azimuth_angle: -1.0
    sun_altitude_angle: 45.0
    fog_density: 3.0
    fog_distance: 0.75
    wetness: 0.0
  ClearSunset:
    cloudiness: 5.0
    precipitation: 0.0
    precipitation_deposits: 0.0
    wind_intensity: 10.0
    sun_azimuth_angle: -1.0
    sun_altitude_angle: 15.0
    fog_density: 2.0
    fog_distance: 0.75
    wetness: 0.0
  CloudySunset:
    cloudiness: 60.0
    precipitation: 0.0
    precipitation_deposits: 0.0
    wind_intensity: 10.0
    sun_azimuth_angle: -1.0
    sun_altitude_angle: 15.0
    fog_density: 3.0
    fog_distance: 0.75
    wetness: 0.0
  WetSunset:
    cloudiness: 5.0
    precipitation: 0.0
    precipitation_deposits: 50.0
    wind_intensity: 10.0
    sun_azimuth_angle: -1.0
    sun_altitude_angle: 15.0
    fog_density: 2.0
    fog_distance: 0.75
    wetness: 0.0
  WetCloudySunset:
    cloudiness: 60.0
    precipitation: 0.0
    precipitation_deposits: 50.0
    wind_intensity: 10.0
    sun_azimuth_angle: -1.0
    sun_altitude_angle: 15.0
    fog_density: 2.0
    fog_distance: 0.75
    wetness: 0.0
  MidRainSunset:
    cloudiness: 60.0
    precipitation: 60.0
    precipitation_deposits: 60.0
    wind_intensity: 60.0
    sun_azimuth_angle: -1.0
    sun_altitude_angle: 15.0
    fog_density: 3.0
    fog_distance: 0.75
    wetness: 0.0
  HardRainSunset:
    cloudiness: 100.0
    precipitation: 100.0
    precipitation_deposits: 90.0
    wind_intensity: 100.0
    sun_azimuth_angle: -1.0
    sun_altitude_angle: 15.0
    fog_density: 7.0
    fog_distance: 0.75
    wetness: 0.0
  SoftRainSunset:
    cloudiness: 20.0
    precipitation: 30.0
    precipitation_deposits: 50.0
    wind_intensity: 30.0
    sun_azimuth_angle: -1.0
    sun_altitude_angle: 15.0
    fog_density: 2.0
    fog_distance: 0.75
    wetness: 0.0
  ClearNight:
    cloudiness: 5.0
    precipitation: 0.0
    precipitation_deposits: 0.0
    wind_intensity: 10.0
    sun_azimuth_angle: -1.0
    sun_altitude_angle: -90.0
    fog_density: 60.0
    fog_distance: 75.0
    wetness: 0.0
  CloudyNight:
    cloudiness: 60.0
    precipitation: 0.0
    precipitation_deposits: 0.0
    wind_intensity: 10.0
    sun_azimuth_angle: -1.0
    sun_altitude_angle: -90.0
    fog_density: 60.0
    fog_distance: 0.75
    wetness: 0.0
  WetNight:
    cloudiness: 5.0
    precipitation: 0.0
    precipitation_deposits: 50.0
    wind_intensity: 10.0
    sun_azimuth_angle: -1.0
    sun_altitude_angle: -90.0
    fog_density: 60.0
    fog_distance: 75.0
    wetness: 60.0
  WetCloudyNight:
    cloudiness: 60.0
    precipitation: 0.0
    precipitation_deposits: 50.0
    wind_intensity: 10.0
    sun_azimuth_angle: -1.0
    sun_altitude_angle: -90.0
    fog_density: 60.0
    fog_distance: 0.75
    wetness: 60.0
  SoftRainNight:
    cloudiness: 60.0
    precipitation: 30.0
    precipitation_deposits: 50.0
    wind_intensity: 30.0
    sun_azimuth_angle: -1.0
    sun_altitude_angle: -90.0
    fog_density: 60.0
    fog_distance: 0.75
    wetness: 60.0
  MidRainyNight:
    cloudiness: 80.0
    precipitation: 60.0
    precipitation_deposits: 60.0
    wind_intensity: 60.0
    sun_azimuth_angle: -1.0
    sun_altitude_angle: -90.0
    fog_density: 60.0
    fog_distance: 0.75
    wetness: 80.0
  HardRainNight:
    cloudiness: 100.0
    precipitation: 100.0
    precipitation_deposits: 90.0
    wind_intensity: 100.0
    sun_azimuth_angle: -1.0
    sun_altitude_angle: -90.0
    fog_density: 100.0
    fog_distance: 0.75
    wetness: 100.0
