<?xml version="1.0" encoding="UTF-8"?>
<!-- asildrive Town02-like town: one 3.5 m lane per direction, 30 km/h, 2 m sidewalks. -->
<edges xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/edges_file.xsd">
    <edge id="e_e1_e2" from="n_e1" to="n_e2" priority="2" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_e2_e1" from="n_e2" to="n_e1" priority="2" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_e2_s2" from="n_e2" to="n_s2" priority="2" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00" shape="200.00,57.00 200.00,25.00 199.92,23.04 199.69,21.09 199.31,19.16 198.78,17.27 198.10,15.43 197.28,13.65 196.32,11.94 195.23,10.31 194.01,8.76 192.68,7.32 191.24,5.99 189.69,4.77 188.06,3.68 186.35,2.72 184.57,1.90 182.73,1.22 180.84,0.69 178.91,0.31 176.96,0.08 175.00,0.00 135.00,0.00"/>
    <edge id="e_s2_e2" from="n_s2" to="n_e2" priority="2" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00" shape="135.00,0.00 175.00,0.00 176.96,0.08 178.91,0.31 180.84,0.69 182.73,1.22 184.57,1.90 186.35,2.72 188.06,3.68 189.69,4.77 191.24,5.99 192.68,7.32 194.01,8.76 195.23,10.31 196.32,11.94 197.28,13.65 198.10,15.43 198.78,17.27 199.31,19.16 199.69,21.09 199.92,23.04 200.00,25.00 200.00,57.00"/>
    <edge id="e_n1_n2" from="n_n1" to="n_n2" priority="2" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_n2_n1" from="n_n2" to="n_n1" priority="2" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_n2_e1" from="n_n2" to="n_e1" priority="2" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00" shape="135.00,200.00 155.00,200.00 156.96,199.96 158.92,199.83 160.87,199.62 162.81,199.32 164.74,198.93 166.65,198.47 168.53,197.92 170.39,197.29 172.22,196.57 174.02,195.78 175.78,194.92 177.50,193.97 179.18,192.95 180.81,191.86 182.39,190.70 183.93,189.47 185.40,188.18 186.82,186.82 188.18,185.40 189.47,183.93 190.70,182.39 191.86,180.81 192.95,179.18 193.97,177.50 194.92,175.78 195.78,174.02 196.57,172.22 197.29,170.39 197.92,168.53 198.47,166.65 198.93,164.74 199.32,162.81 199.62,160.87 199.83,158.92 199.96,156.96 200.00,155.00 200.00,114.00"/>
    <edge id="e_e1_n2" from="n_e1" to="n_n2" priority="2" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00" shape="200.00,114.00 200.00,155.00 199.96,156.96 199.83,158.92 199.62,160.87 199.32,162.81 198.93,164.74 198.47,166.65 197.92,168.53 197.29,170.39 196.57,172.22 195.78,174.02 194.92,175.78 193.97,177.50 192.95,179.18 191.86,180.81 190.70,182.39 189.47,183.93 188.18,185.40 186.82,186.82 185.40,188.18 183.93,189.47 182.39,190.70 180.81,191.86 179.18,192.95 177.50,193.97 175.78,194.92 174.02,195.78 172.22,196.57 170.39,197.29 168.53,197.92 166.65,198.47 164.74,198.93 162.81,199.32 160.87,199.62 158.92,199.83 156.96,199.96 155.00,200.00 135.00,200.00"/>
    <edge id="e_nw_n1" from="n_nw" to="n_n1" priority="2" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_n1_nw" from="n_n1" to="n_nw" priority="2" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_s1_sw" from="n_s1" to="n_sw" priority="2" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_sw_s1" from="n_sw" to="n_s1" priority="2" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_s2_s1" from="n_s2" to="n_s1" priority="2" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_s1_s2" from="n_s1" to="n_s2" priority="2" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_sw_w1" from="n_sw" to="n_w1" priority="2" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_w1_sw" from="n_w1" to="n_sw" priority="2" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_w1_nw" from="n_w1" to="n_nw" priority="2" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_nw_w1" from="n_nw" to="n_w1" priority="2" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_n1_c1" from="n_n1" to="n_c1" priority="1" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_c1_n1" from="n_c1" to="n_n1" priority="1" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_w1_c1" from="n_w1" to="n_c1" priority="1" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_c1_w1" from="n_c1" to="n_w1" priority="1" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_c1_c2" from="n_c1" to="n_c2" priority="1" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00" shape="65.00,100.00 80.00,100.00 81.96,100.06 83.92,100.24 85.86,100.54 87.77,100.96 89.66,101.49 91.52,102.14 93.33,102.90 95.09,103.77 96.79,104.75 98.43,105.82 100.00,107.00 101.57,108.18 103.21,109.25 104.91,110.23 106.67,111.10 108.48,111.86 110.34,112.51 112.23,113.04 114.14,113.46 116.08,113.76 118.04,113.94 120.00,114.00 135.00,114.00"/>
    <edge id="e_c2_c1" from="n_c2" to="n_c1" priority="1" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00" shape="135.00,114.00 120.00,114.00 118.04,113.94 116.08,113.76 114.14,113.46 112.23,113.04 110.34,112.51 108.48,111.86 106.67,111.10 104.91,110.23 103.21,109.25 101.57,108.18 100.00,107.00 98.43,105.82 96.79,104.75 95.09,103.77 93.33,102.90 91.52,102.14 89.66,101.49 87.77,100.96 85.86,100.54 83.92,100.24 81.96,100.06 80.00,100.00 65.00,100.00"/>
    <edge id="e_c1_s1" from="n_c1" to="n_s1" priority="1" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_s1_c1" from="n_s1" to="n_c1" priority="1" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_n2_c2" from="n_n2" to="n_c2" priority="1" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_c2_n2" from="n_c2" to="n_n2" priority="1" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_c2_e1" from="n_c2" to="n_e1" priority="1" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_e1_c2" from="n_e1" to="n_c2" priority="1" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_c2_m2" from="n_c2" to="n_m2" priority="1" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_m2_c2" from="n_m2" to="n_c2" priority="1" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_m2_s2" from="n_m2" to="n_s2" priority="1" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_s2_m2" from="n_s2" to="n_m2" priority="1" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_m2_e2" from="n_m2" to="n_e2" priority="1" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
    <edge id="e_e2_m2" from="n_e2" to="n_m2" priority="1" numLanes="1" speed="8.33" width="3.50" sidewalkWidth="2.00"/>
</edges>
