<?xml version="1.0"?>
<!-- Fig. 5.1: top level of the kinematics simulation (SPEC 4.1). For each of the three wheels:
     the steering-rate computation (Fig. 5.4), the wheel path integrated from that rate
     (Fig. 5.5) and the reference wheel position (Fig. 5.6, inside Fig. 5.4), compared as in
     the dissertation: r_i,s against r_i,r, the integrated steering angle against the
     unwrapped atan2 angle, and l_i,s = |r_i,s - [X, Y]| (S-74) against l_i.
     theta = R_3 / l_u and thetadot = U T_3 / l_u come from the workspace reference (S-66).
     The arc length, its speed and the reference generators (Fig. 5.7, 5.2, 5.3 / 5.17) are
     inputs, wired by each experiment file. -->
<diagram figure="5.1" title="Kinematics simulation, top level">
  <param name="geometry" type="string" value="prototype"/>  <!-- prototype | offset -->
  <param name="d" value="0"/>                                <!-- offset geometry [m] -->
  <param name="l_u" value="1"/>                              <!-- unit constant [m/rad] -->
  <inport name="U"/>
  <inport name="R"/> <inport name="T"/> <inport name="kN"/>
  <inport name="E1"/> <inport name="dE1"/> <inport name="ddE1"/>
  <inport name="E2"/> <inport name="dE2"/> <inport name="ddE2"/>
  <inport name="E3"/> <inport name="dE3"/> <inport name="ddE3"/>

  <!-- robot pose and angular rate from the workspace reference -->
  <block id="R_split" type="Demux" outputs="3"/>
  <block id="theta" type="Gain" k="1/l_u"/>
  <block id="T3" type="Selector" indices="3"/>
  <block id="UT3" type="Product" ops="**"/>
  <block id="theta_dot" type="Gain" k="1/l_u"/>
  <block id="centre" type="Mux" widths="[1 1]"/>
  <connect from="R" to="R_split.in"/>
  <connect from="R_split.out3" to="theta.in"/>
  <connect from="T" to="T3.in"/>
  <connect from="U" to="UT3.in1"/>
  <connect from="T3.out" to="UT3.in2"/>
  <connect from="UT3.out" to="theta_dot.in"/>
  <connect from="R_split.out1" to="centre.in1"/>
  <connect from="R_split.out2" to="centre.in2"/>

  <!-- wheel 1 -->
  <subsystem id="wheel_1" file="fig_5_4_steering_rate.xml" geometry="${geometry}" d="d" l_u="l_u"/>
  <subsystem id="path_1" file="fig_5_5_wheel_path.xml"/>
  <block id="rel_1" type="Sum" signs="+-"/>
  <block id="l_1" type="Norm"/>
  <block id="r_split_1" type="Demux" outputs="2"/>
  <block id="rref_split_1" type="Demux" outputs="2"/>
  <connect from="R" to="wheel_1.R"/> <connect from="T" to="wheel_1.T"/> <connect from="kN" to="wheel_1.kN"/>
  <connect from="E1" to="wheel_1.E"/> <connect from="dE1" to="wheel_1.dE"/> <connect from="ddE1" to="wheel_1.ddE"/>
  <connect from="U" to="wheel_1.U"/>
  <connect from="wheel_1.phi_dot" to="path_1.phi_dot"/>
  <connect from="theta_dot.out" to="path_1.theta_dot"/>
  <connect from="theta.out" to="path_1.theta"/>
  <connect from="wheel_1.u" to="path_1.u"/>
  <connect from="wheel_1.phi_atan2" to="path_1.phi0"/>
  <connect from="wheel_1.r_ref" to="path_1.r0"/>
  <connect from="path_1.r" to="rel_1.in1"/>
  <connect from="centre.out" to="rel_1.in2"/>
  <connect from="rel_1.out" to="l_1.in"/>
  <connect from="path_1.r" to="r_split_1.in"/>
  <connect from="wheel_1.r_ref" to="rref_split_1.in"/>
  <outport name="phi1" from="path_1.phi"/>
  <outport name="phi1_c" from="path_1.phi_c"/>
  <outport name="phi1_ref" from="wheel_1.phi_ref"/>
  <outport name="phi1_atan2" from="wheel_1.phi_atan2"/>
  <outport name="phidot1" from="wheel_1.phi_dot"/>
  <outport name="u1" from="wheel_1.u"/>
  <outport name="x1" from="r_split_1.out1"/>
  <outport name="y1" from="r_split_1.out2"/>
  <outport name="x1_ref" from="rref_split_1.out1"/>
  <outport name="y1_ref" from="rref_split_1.out2"/>
  <outport name="l1" from="l_1.out"/>

  <!-- wheel 2 -->
  <subsystem id="wheel_2" file="fig_5_4_steering_rate.xml" geometry="${geometry}" d="d" l_u="l_u"/>
  <subsystem id="path_2" file="fig_5_5_wheel_path.xml"/>
  <block id="rel_2" type="Sum" signs="+-"/>
  <block id="l_2" type="Norm"/>
  <block id="r_split_2" type="Demux" outputs="2"/>
  <block id="rref_split_2" type="Demux" outputs="2"/>
  <connect from="R" to="wheel_2.R"/> <connect from="T" to="wheel_2.T"/> <connect from="kN" to="wheel_2.kN"/>
  <connect from="E2" to="wheel_2.E"/> <connect from="dE2" to="wheel_2.dE"/> <connect from="ddE2" to="wheel_2.ddE"/>
  <connect from="U" to="wheel_2.U"/>
  <connect from="wheel_2.phi_dot" to="path_2.phi_dot"/>
  <connect from="theta_dot.out" to="path_2.theta_dot"/>
  <connect from="theta.out" to="path_2.theta"/>
  <connect from="wheel_2.u" to="path_2.u"/>
  <connect from="wheel_2.phi_atan2" to="path_2.phi0"/>
  <connect from="wheel_2.r_ref" to="path_2.r0"/>
  <connect from="path_2.r" to="rel_2.in1"/>
  <connect from="centre.out" to="rel_2.in2"/>
  <connect from="rel_2.out" to="l_2.in"/>
  <connect from="path_2.r" to="r_split_2.in"/>
  <connect from="wheel_2.r_ref" to="rref_split_2.in"/>
  <outport name="phi2" from="path_2.phi"/>
  <outport name="phi2_c" from="path_2.phi_c"/>
  <outport name="phi2_ref" from="wheel_2.phi_ref"/>
  <outport name="phi2_atan2" from="wheel_2.phi_atan2"/>
  <outport name="phidot2" from="wheel_2.phi_dot"/>
  <outport name="u2" from="wheel_2.u"/>
  <outport name="x2" from="r_split_2.out1"/>
  <outport name="y2" from="r_split_2.out2"/>
  <outport name="x2_ref" from="rref_split_2.out1"/>
  <outport name="y2_ref" from="rref_split_2.out2"/>
  <outport name="l2" from="l_2.out"/>

  <!-- wheel 3 -->
  <subsystem id="wheel_3" file="fig_5_4_steering_rate.xml" geometry="${geometry}" d="d" l_u="l_u"/>
  <subsystem id="path_3" file="fig_5_5_wheel_path.xml"/>
  <block id="rel_3" type="Sum" signs="+-"/>
  <block id="l_3" type="Norm"/>
  <block id="r_split_3" type="Demux" outputs="2"/>
  <block id="rref_split_3" type="Demux" outputs="2"/>
  <connect from="R" to="wheel_3.R"/> <connect from="T" to="wheel_3.T"/> <connect from="kN" to="wheel_3.kN"/>
  <connect from="E3" to="wheel_3.E"/> <connect from="dE3" to="wheel_3.dE"/> <connect from="ddE3" to="wheel_3.ddE"/>
  <connect from="U" to="wheel_3.U"/>
  <connect from="wheel_3.phi_dot" to="path_3.phi_dot"/>
  <connect from="theta_dot.out" to="path_3.theta_dot"/>
  <connect from="theta.out" to="path_3.theta"/>
  <connect from="wheel_3.u" to="path_3.u"/>
  <connect from="wheel_3.phi_atan2" to="path_3.phi0"/>
  <connect from="wheel_3.r_ref" to="path_3.r0"/>
  <connect from="path_3.r" to="rel_3.in1"/>
  <connect from="centre.out" to="rel_3.in2"/>
  <connect from="rel_3.out" to="l_3.in"/>
  <connect from="path_3.r" to="r_split_3.in"/>
  <connect from="wheel_3.r_ref" to="rref_split_3.in"/>
  <outport name="phi3" from="path_3.phi"/>
  <outport name="phi3_c" from="path_3.phi_c"/>
  <outport name="phi3_ref" from="wheel_3.phi_ref"/>
  <outport name="phi3_atan2" from="wheel_3.phi_atan2"/>
  <outport name="phidot3" from="wheel_3.phi_dot"/>
  <outport name="u3" from="wheel_3.u"/>
  <outport name="x3" from="r_split_3.out1"/>
  <outport name="y3" from="r_split_3.out2"/>
  <outport name="x3_ref" from="rref_split_3.out1"/>
  <outport name="y3_ref" from="rref_split_3.out2"/>
  <outport name="l3" from="l_3.out"/>

  <outport name="X" from="R_split.out1"/>
  <outport name="Y" from="R_split.out2"/>
  <outport name="theta" from="theta.out"/>
  <outport name="theta_dot" from="theta_dot.out"/>
</diagram>
