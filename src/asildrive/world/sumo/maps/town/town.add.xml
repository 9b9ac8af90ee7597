<?xml version="1.0" encoding="UTF-8"?>
<!-- asildrive Town02-like town: kerbside parking (vehicles park off the lane). -->
<additional xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/additional_file.xsd">
    <parkingArea id="pa_sw_s1" lane="e_sw_s1_1" startPos="20.00" endPos="41.00" roadsideCapacity="3" onRoad="false" width="2.20"/>
    <parkingArea id="pa_n1_n2" lane="e_n1_n2_1" startPos="10.00" endPos="40.00" roadsideCapacity="5" onRoad="false" width="2.20"/>
    <parkingArea id="pa_e1_e2" lane="e_e1_e2_1" startPos="5.00" endPos="25.00" roadsideCapacity="3" onRoad="false" width="2.20"/>
    <parkingArea id="pa_nw_w1" lane="e_nw_w1_1" startPos="25.00" endPos="55.00" roadsideCapacity="5" onRoad="false" width="2.20"/>
</additional>
