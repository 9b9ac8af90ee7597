schema: asildrive.routes/1
network: town
generated_by: asildrive routes generate --net town --count 24 --seed 0 --out src/asildrive/world/routes/town.yaml
  --prefix town_
routes:
- name: town_00
  split: dev
  start: e_s2_m2
  turns:
  - right
  - left
  - straight
  - straight
  - straight
  - left
  - straight
  - right
  - straight
  - right
  - straight
  - straight
  weather: CloudyNoon
  hazards:
  - kind: lead_brake
    road: e_e1_n2
- name: town_01
  split: test
  start: e_s2_s1
  turns:
  - right
  - right
  - straight
  - left
  - straight
  - left
  - right
  - right
  - straight
  - straight
  - straight
  weather: MidRainSunset
  hazards:
  - kind: lead_brake
    road: e_s1_c1
- name: town_02
  split: dev
  start: e_m2_c2
  turns:
  - right
  - left
  - left
  - right
  - left
  - left
  - left
  - right
  - right
  weather: ClearNight
  hazards:
  - kind: pedestrian_crossing
    road: e_e1_n2
- name: town_03
  split: test
  start: e_s1_c1
  turns:
  - right
  - straight
  - right
  - straight
  - straight
  weather: ClearNoon
  hazards:
  - kind: red_light
    road: e_c1_c2
- name: town_04
  split: dev
  start: e_n1_nw
  turns:
  - straight
  - left
  - straight
  weather: WetSunset
  hazards:
  - kind: red_light
    road: e_s1_c1
- name: town_05
  split: test
  start: e_s2_e2
  turns:
  - left
  - left
  - right
  - straight
  - straight
  weather: MidRainyNight
  hazards:
  - kind: occluded_junction
    road: e_e2_m2
- name: town_06
  split: dev
  start: e_s2_m2
  turns:
  - straight
  - left
  - right
  - right
  - straight
  weather: CloudyNoon
  hazards:
  - kind: occluded_junction
    road: e_n1_n2
- name: town_07
  split: test
  start: e_s1_sw
  turns:
  - straight
  - right
  - right
  - left
  - straight
  - left
  - right
  - left
  - straight
  - straight
  weather: HardRainSunset
  hazards:
  - kind: occluded_junction
    road: e_sw_w1
- name: town_08
  split: dev
  start: e_e1_n2
  turns:
  - straight
  - straight
  - left
  weather: HardRainNight
  hazards:
  - kind: cyclist_ahead
    road: e_nw_w1
- name: town_09
  split: test
  start: e_sw_w1
  turns:
  - right
  - straight
  - straight
  - right
  - right
  - left
  - right
  - right
  - straight
  weather: ClearSunset
  hazards:
  - kind: cyclist_ahead
    road: e_s1_c1
- name: town_10
  split: dev
  start: e_n2_n1
  turns:
  - left
  - right
  - left
  - left
  - right
  - left
  - right
  - right
  - left
  - left
  - right
  - right
  - straight
  - left
  - left
  weather: WetCloudyNoon
  hazards:
  - kind: close_lead
    road: e_n1_c1
- name: town_11
  split: test
  start: e_n1_nw
  turns:
  - left
  - straight
  - left
  - right
  - straight
  - right
  - right
  - left
  - right
  - right
  - right
  - straight
  - straight
  - right
  - right
  weather: WetNight
  hazards:
  - kind: close_lead
    road: e_nw_w1
- name: town_12
  split: dev
  start: e_w1_nw
  turns:
  - right
  - left
  - left
  - left
  - straight
  - left
  - right
  - right
  weather: ClearSunset
  hazards:
  - kind: sensor_fault
    road: e_nw_n1
- name: town_13
  split: test
  start: e_c2_n2
  turns:
  - right
  - straight
  - right
  - right
  - right
  - left
  - left
  - right
  - right
  weather: WetSunset
  hazards:
  - kind: sensor_fault
    road: e_n2_e1
- name: town_14
  split: dev
  start: e_s1_s2
  turns:
  - straight
  - straight
  - left
  - straight
  - left
  - right
  - right
  - left
  weather: MidRainyNight
  hazards:
  - kind: blocked_lane
    road: e_s2_e2
    duration_s: 20.0
- name: town_15
  split: test
  start: e_s2_e2
  turns:
  - left
  - left
  - right
  - right
  - straight
  - right
  - straight
  - right
  - right
  - left
  - left
  - right
  - left
  weather: CloudyNoon
  hazards:
  - kind: blocked_lane
    road: e_s1_c1
    duration_s: 20.0
- name: town_16
  split: dev
  start: e_sw_s1
  turns:
  - left
  - right
  - left
  - left
  - left
  - straight
  - right
  - straight
  - straight
  - right
  - right
  weather: MidRainyNoon
  hazards:
  - kind: lead_brake
    road: e_s1_c1
- name: town_17
  split: test
  start: e_n2_e1
  turns:
  - right
  - straight
  - right
  - right
  - right
  - straight
  weather: ClearNight
  hazards:
  - kind: lead_brake
    road: e_c1_n1
- name: town_18
  split: dev
  start: e_c1_w1
  turns:
  - right
  - straight
  - straight
  - right
  - straight
  - left
  - left
  - left
  - straight
  - straight
  - left
  - straight
  - straight
  weather: CloudyNoon
  hazards:
  - kind: pedestrian_crossing
    road: e_c1_s1
- name: town_19
  split: test
  start: e_w1_nw
  turns:
  - straight
  - straight
  - straight
  - straight
  - right
  - right
  - left
  - left
  - straight
  - right
  - left
  - left
  - right
  - right
  weather: MidRainyNoon
  hazards:
  - kind: pedestrian_crossing
    road: e_n1_nw
- name: town_20
  split: dev
  start: e_c1_w1
  turns:
  - right
  - right
  - straight
  - left
  - straight
  - straight
  - left
  - left
  - left
  - right
  - straight
  - right
  - right
  weather: CloudyNight
  hazards:
  - kind: red_light
    road: e_nw_n1
- name: town_21
  split: test
  start: e_c2_c1
  turns:
  - left
  - left
  - left
  - right
  - right
  - straight
  - right
  weather: ClearSunset
  hazards:
  - kind: red_light
    road: e_s1_s2
- name: town_22
  split: dev
  start: e_s1_c1
  turns:
  - right
  - left
  - left
  - left
  - straight
  - right
  - straight
  - straight
  weather: WetCloudyNoon
  hazards:
  - kind: occluded_junction
    road: e_c2_n2
- name: town_23
  split: test
  start: e_w1_c1
  turns:
  - left
  - left
  - straight
  - left
  - left
  - right
  - straight
  - straight
  - right
  - left
  - straight
  - left
  weather: WetNight
  hazards:
  - kind: occluded_junction
    road: e_nw_w1
