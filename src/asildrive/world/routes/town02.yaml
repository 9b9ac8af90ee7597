schema: asildrive.routes/1
network: town02
generated_by: asildrive routes generate --net town02 --town02 ../shared/maps/Town02.xodr --count 24 --seed
  0 --out src/asildrive/world/routes/town02.yaml --prefix town02_
routes:
- name: town02_00
  split: dev
  start: '18'
  turns:
  - straight
  - right
  - left
  - left
  - right
  - right
  - straight
  - right
  - straight
  weather: CloudySunset
  hazards:
  - kind: lead_brake
    road: '-0'
- name: town02_01
  split: test
  start: '11'
  turns:
  - straight
  - left
  - left
  - left
  - right
  - right
  - right
  - straight
  - left
  weather: HardRainSunset
  hazards:
  - kind: lead_brake
    road: '-11'
- name: town02_02
  split: dev
  start: '-17'
  turns:
  - right
  - right
  - straight
  - right
  weather: HardRainNight
  hazards:
  - kind: red_light
    road: '19'
- name: town02_03
  split: test
  start: '5'
  turns:
  - straight
  - left
  - left
  - straight
  - right
  - right
  - right
  - left
  - right
  - right
  - right
  - left
  weather: CloudyNoon
  hazards:
  - kind: red_light
    road: '0'
- name: town02_04
  split: dev
  start: '-12'
  turns:
  - left
  - right
  - left
  - left
  - right
  - left
  weather: SoftRainSunset
  hazards:
  - kind: red_light
    road: '1'
- name: town02_05
  split: test
  start: '-4'
  turns:
  - right
  - straight
  - right
  - straight
  - right
  - left
  - right
  - right
  - right
  - straight
  - right
  - right
  weather: WetCloudyNight
  hazards:
  - kind: red_light
    road: '7'
- name: town02_06
  split: dev
  start: '2'
  turns:
  - straight
  - left
  - right
  - right
  - right
  - straight
  - right
  weather: CloudySunset
  hazards:
  - kind: cyclist_ahead
    road: '-19'
- name: town02_07
  split: test
  start: '18'
  turns:
  - straight
  - right
  - straight
  - left
  - straight
  - left
  weather: MidRainyNoon
  hazards:
  - kind: cyclist_ahead
    road: '-0'
- name: town02_08
  split: dev
  start: '-15'
  turns:
  - left
  - straight
  - right
  - right
  - left
  - right
  weather: MidRainyNight
  hazards:
  - kind: cyclist_ahead
    road: '-12'
- name: town02_09
  split: test
  start: '7'
  turns:
  - left
  - left
  - right
  - left
  weather: ClearNoon
  hazards:
  - kind: cyclist_ahead
    road: '-19'
- name: town02_10
  split: dev
  start: '-2'
  turns:
  - right
  - straight
  - straight
  - left
  - straight
  - straight
  - left
  - right
  - left
  weather: SoftRainNoon
  hazards:
  - kind: close_lead
    road: '-0'
- name: town02_11
  split: test
  start: '6'
  turns:
  - left
  - left
  - left
  - straight
  - left
  - right
  - straight
  - right
  - straight
  weather: WetNight
  hazards:
  - kind: close_lead
    road: '-15'
- name: town02_12
  split: dev
  start: '15'
  turns:
  - right
  - left
  - right
  - right
  - left
  - right
  weather: CloudyNoon
  hazards:
  - kind: sensor_fault
    road: '6'
- name: town02_13
  split: test
  start: '-11'
  turns:
  - right
  - left
  - left
  - left
  weather: MidRainyNoon
  hazards:
  - kind: sensor_fault
    road: '4'
- name: town02_14
  split: dev
  start: '8'
  turns:
  - straight
  - left
  - straight
  - straight
  - left
  - straight
  - straight
  - right
  - straight
  weather: WetCloudyNight
  hazards:
  - kind: blocked_lane
    road: '-19'
    duration_s: 20.0
- name: town02_15
  split: test
  start: '-0'
  turns:
  - straight
  - straight
  - right
  - straight
  - right
  - left
  - left
  - left
  weather: ClearSunset
  hazards:
  - kind: blocked_lane
    road: '12'
    duration_s: 20.0
- name: town02_16
  split: dev
  start: '11'
  turns:
  - straight
  - right
  - right
  - straight
  - left
  - right
  - right
  - left
  weather: SoftRainNoon
  hazards:
  - kind: lead_brake
    road: '19'
- name: town02_17
  split: test
  start: '1'
  turns:
  - left
  - straight
  - right
  - left
  - right
  - right
  - right
  - left
  - right
  - right
  - right
  weather: SoftRainNight
  hazards:
  - kind: lead_brake
    road: '-5'
- name: town02_18
  split: dev
  start: '7'
  turns:
  - left
  - left
  - straight
  - right
  - right
  weather: ClearSunset
  hazards:
  - kind: red_light
    road: '-19'
- name: town02_19
  split: test
  start: '-6'
  turns:
  - left
  - left
  - straight
  weather: HardRainNoon
  hazards:
  - kind: pedestrian_crossing
    road: '-12'
- name: town02_20
  split: dev
  start: '-18'
  turns:
  - straight
  - straight
  - left
  - left
  - right
  - right
  - left
  - left
  weather: WetNight
  hazards:
  - kind: red_light
    road: '-19'
- name: town02_21
  split: test
  start: '-6'
  turns:
  - right
  - right
  - right
  - left
  - left
  - left
  - straight
  - right
  - straight
  weather: ClearSunset
  hazards:
  - kind: red_light
    road: '5'
- name: town02_22
  split: dev
  start: '5'
  turns:
  - straight
  - right
  - straight
  - straight
  weather: SoftRainNoon
  hazards:
  - kind: cyclist_ahead
    road: '12'
- name: town02_23
  split: test
  start: '9'
  turns:
  - left
  - right
  - right
  - straight
  - right
  - straight
  - right
  - right
  - right
  - left
  - left
  - straight
  weather: ClearNight
  hazards:
  - kind: cyclist_ahead
    road: '19'
