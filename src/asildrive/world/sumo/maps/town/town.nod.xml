<?xml version="1.0" encoding="UTF-8"?>
<!-- asildrive Town02-like town: junctions. Own layout, not CARLA's map. -->
<nodes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/nodes_file.xsd">
    <node id="n_nw" x="0.00" y="200.00" type="priority" radius="8.00"/>
    <node id="n_n1" x="65.00" y="200.00" type="traffic_light" tlType="static" radius="8.00"/>
    <node id="n_n2" x="135.00" y="200.00" type="priority" radius="8.00"/>
    <node id="n_w1" x="0.00" y="100.00" type="priority" radius="8.00"/>
    <node id="n_c1" x="65.00" y="100.00" type="traffic_light" tlType="static" radius="8.00"/>
    <node id="n_c2" x="135.00" y="114.00" type="traffic_light" tlType="static" radius="8.00"/>
    <node id="n_e1" x="200.00" y="114.00" type="traffic_light" tlType="static" radius="8.00"/>
    <node id="n_m2" x="135.00" y="57.00" type="allway_stop" radius="8.00"/>
    <node id="n_e2" x="200.00" y="57.00" type="priority_stop" radius="8.00"/>
    <node id="n_sw" x="0.00" y="0.00" type="priority" radius="8.00"/>
    <node id="n_s1" x="65.00" y="0.00" type="right_before_left" radius="8.00"/>
    <node id="n_s2" x="135.00" y="0.00" type="traffic_light" tlType="static" radius="8.00"/>
</nodes>
