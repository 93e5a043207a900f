<?xml version="1.0"?>
<!-- E-7.3L (SPEC 5.3): the prototype experiment on a straight line, in simulation: the
     reference X = 0.464 m along +Y with l_ref = 0.2 m; the robot starts off the reference at
     R0 = (0.4536, 0.0113, 0.0339) with l0 = 0.226 m and is pushed 0.4 m along +Y at 0.1 m/s
     (SPEC P-8). Gains G1 = 50, G2 = 20, G3 = 10, L = 1 m (P-9). Plant, sensing and ideal
     steering: SPEC Appendix B (P-7). Figures 7.6-7.11. -->
<diagram name="exp_7_3_line" title="E-7.3L: straight line, closed loop" t_end="4" solver="cvode-bdf" rtol="1e-8" atol="1e-10"
         output_step="0.01">
  <!-- CVODE (BDF) integrates the continuous plant between the 1 ms sample hits of the
       controller; every hit is a stop time, so the hold values change exactly there. -->
  <subsystem id="loop" file="closed_loop_7_3.xml" path="line" x0="0.464" q0="[0.4536 0.0113 0.0339 0.226]" l_ref="0.2"
             G1="[50 50 50]" G2="[20 20 20]" G3="10" U1="0.1" U2="0.1" t_switch="4"/>
  <!-- logged columns (contract: s_hat, X, Y, theta, l, l_ref, phi{i}, phidot{i}, X_ref,
       Y_ref, theta_ref). phi{i}/phidot{i} are body-frame steering angles and rates, what the
       steering encoders measure (Fig. 7.9, 7.10): phi{i} measured, phi{i}_ref the reference
       angle (nominal, at s_hat), phidot{i} the commanded rate (compensation included) and
       phidot{i}_meas the measured one; phi{i}_world and phi{i}_world_ref are the world angles. -->
  <block id="R_split" type="Demux" outputs="3"/>
  <block id="Rref_split" type="Demux" outputs="3"/>
  <block id="phi_split" type="Demux" outputs="3"/>
  <block id="phiw_split" type="Demux" outputs="3"/>
  <block id="phiref_split" type="Demux" outputs="3"/>
  <block id="phiwref_split" type="Demux" outputs="3"/>
  <block id="cmd_split" type="Demux" outputs="3"/>
  <block id="meas_split" type="Demux" outputs="3"/>
  <block id="l_err" type="Sum" signs="+-"/>
  <connect from="loop.R" to="R_split.in"/>
  <connect from="loop.R_ref" to="Rref_split.in"/>
  <connect from="loop.phi_c" to="phi_split.in"/>
  <connect from="loop.phi" to="phiw_split.in"/>
  <connect from="loop.phi_c_ref" to="phiref_split.in"/>
  <connect from="loop.phi_ref" to="phiwref_split.in"/>
  <connect from="loop.phidot_c_cmd" to="cmd_split.in"/>
  <connect from="loop.phidot_c_meas" to="meas_split.in"/>
  <connect from="loop.l" to="l_err.in1"/>
  <connect from="loop.l_ref" to="l_err.in2"/>
  <log signal="loop.s_hat" name="s_hat"/>
  <log signal="loop.U_push" name="U_push"/>
  <log signal="loop.U" name="U"/>
  <log signal="R_split.out1" name="X"/>
  <log signal="R_split.out2" name="Y"/>
  <log signal="R_split.out3" name="theta"/>
  <log signal="Rref_split.out1" name="X_ref"/>
  <log signal="Rref_split.out2" name="Y_ref"/>
  <log signal="Rref_split.out3" name="theta_ref"/>
  <log signal="loop.l" name="l"/>
  <log signal="loop.l_ref" name="l_ref"/>
  <log signal="l_err.out" name="l_err"/>
  <log signal="phi_split.out1" name="phi1"/>
  <log signal="phiref_split.out1" name="phi1_ref"/>
  <log signal="phiw_split.out1" name="phi1_world"/>
  <log signal="phiwref_split.out1" name="phi1_world_ref"/>
  <log signal="cmd_split.out1" name="phidot1"/>
  <log signal="meas_split.out1" name="phidot1_meas"/>
  <log signal="loop.r1" name="r1"/>
  <log signal="loop.r1_ref" name="r1_ref"/>
  <log signal="phi_split.out2" name="phi2"/>
  <log signal="phiref_split.out2" name="phi2_ref"/>
  <log signal="phiw_split.out2" name="phi2_world"/>
  <log signal="phiwref_split.out2" name="phi2_world_ref"/>
  <log signal="cmd_split.out2" name="phidot2"/>
  <log signal="meas_split.out2" name="phidot2_meas"/>
  <log signal="loop.r2" name="r2"/>
  <log signal="loop.r2_ref" name="r2_ref"/>
  <log signal="phi_split.out3" name="phi3"/>
  <log signal="phiref_split.out3" name="phi3_ref"/>
  <log signal="phiw_split.out3" name="phi3_world"/>
  <log signal="phiwref_split.out3" name="phi3_world_ref"/>
  <log signal="cmd_split.out3" name="phidot3"/>
  <log signal="meas_split.out3" name="phidot3_meas"/>
  <log signal="loop.r3" name="r3"/>
  <log signal="loop.r3_ref" name="r3_ref"/>

  <figure id="fig_7_6" number="7.6" caption="${loop.path?line=Straight line|helix=Helix c = ${loop.c}|user=User path}: workspace path" layout="1x2" size="1250x700"
          note="left: path (solid: robot centre; crosses: reference at s_hat; arrows: theta, robot black, reference red); right: the 1 cm start offset, zoomed">
    <panel xlabel="X [m]" ylabel="Y [m]" aspect="equal">
      <series x="X" y="Y" style="line" width="2" color="black" title="robot centre"/>
      <series x="X_ref" y="Y_ref" style="cross" every="20" color="#d62728" title="reference R(s_hat)"/>
      <arrows x="X" y="Y" dx="cos(theta)" dy="sin(theta)" scale="0.03" every="40" color="black" title="robot orientation"/>
      <arrows x="X_ref" y="Y_ref" dx="cos(theta_ref)" dy="sin(theta_ref)" scale="0.03" every="40" color="#d62728" title="reference orientation"/>
    </panel>
    <panel xlabel="${loop.path?line=Y [m] (along the line)|*=Y [m]}" ylabel="${loop.path?line=lateral offset X - X_ref [cm]|*=X - X_ref [cm]}" legend="below">
      <series x="Y" y="100*(X - X_ref)" style="line" width="2" color="black" title="robot centre - reference (zoomed)"/>
      <series x="Y_ref" y="0*Y_ref" style="dashed" color="#d62728" title="reference (offset 0)"/>
    </panel>
  </figure>
  <figure id="fig_7_7" number="7.7" caption="${loop.path?line=Straight line|helix=Helix c = ${loop.c}|user=User path}: wheel paths" xlabel="x [m]" ylabel="y [m]" aspect="equal" size="900x800"
          note="solid: simulated wheels; crosses: reference wheel paths (l_ref at s_hat); dashed: robot outline">
    <series x="X" y="Y" style="line" width="2" color="black" title="centre"/>
    <series x="r1[1]" y="r1[2]" style="line" color="#1f77b4" title="wheel 1"/>
    <series x="r2[1]" y="r2[2]" style="line" color="#d62728" title="wheel 2"/>
    <series x="r3[1]" y="r3[2]" style="line" color="#2ca02c" title="wheel 3"/>
    <series x="r1_ref[1]" y="r1_ref[2]" style="cross" every="20" color="#1f77b4" title="wheel 1 reference"/>
    <series x="r2_ref[1]" y="r2_ref[2]" style="cross" every="20" color="#d62728" title="wheel 2 reference"/>
    <series x="r3_ref[1]" y="r3_ref[2]" style="cross" every="20" color="#2ca02c" title="wheel 3 reference"/>
    <polygon x="r1[1] r2[1] r3[1]" y="r1[2] r2[2] r3[2]" every="100" style="dashed" color="gray40" title="robot outline"/>
  </figure>
  <figure id="fig_7_8" number="7.8" caption="${loop.path?line=Straight line|helix=Helix c = ${loop.c}|user=User path}: X, Y and theta" layout="3x1" size="900x950">
    <panel xlabel="t [s]" ylabel="X [m]"> <series x="t" y="X" title="X"/> <series x="t" y="X_ref" style="cross" every="25" title="X reference"/> </panel>
    <panel xlabel="t [s]" ylabel="Y [m]"> <series x="t" y="Y" title="Y"/> <series x="t" y="Y_ref" style="cross" every="25" title="Y reference"/> </panel>
    <panel xlabel="t [s]" ylabel="theta [rad]"> <series x="t" y="theta" title="theta"/> <series x="t" y="theta_ref" style="cross" every="25" title="theta reference"/> </panel>
  </figure>
  <figure id="fig_7_9" number="7.9" caption="${loop.path?line=Straight line|helix=Helix c = ${loop.c}|user=User path}: steering angles" layout="2x1" size="900x950"
          note="top: world frame; bottom: body frame (what the steering encoders measure)">
    <panel xlabel="t [s]" ylabel="world steering angle [rad]">
      <series x="t" y="phi1_world" color="#1f77b4" title="wheel 1"/>
      <series x="t" y="phi2_world" color="#d62728" title="wheel 2"/>
      <series x="t" y="phi3_world" color="#2ca02c" title="wheel 3"/>
      <series x="t" y="phi1_world_ref" style="cross" every="25" color="#1f77b4" title="wheel 1 reference"/>
      <series x="t" y="phi2_world_ref" style="cross" every="25" color="#d62728" title="wheel 2 reference"/>
      <series x="t" y="phi3_world_ref" style="cross" every="25" color="#2ca02c" title="wheel 3 reference"/>
    </panel>
    <panel xlabel="t [s]" ylabel="body-frame steering angle [rad]">
      <series x="t" y="phi1" color="#1f77b4" title="wheel 1"/>
      <series x="t" y="phi2" color="#d62728" title="wheel 2"/>
      <series x="t" y="phi3" color="#2ca02c" title="wheel 3"/>
      <series x="t" y="phi1_ref" style="cross" every="25" color="#1f77b4" title="wheel 1 reference"/>
      <series x="t" y="phi2_ref" style="cross" every="25" color="#d62728" title="wheel 2 reference"/>
      <series x="t" y="phi3_ref" style="cross" every="25" color="#2ca02c" title="wheel 3 reference"/>
    </panel>
  </figure>
  <figure id="fig_7_10" number="7.10" caption="${loop.path?line=Straight line|helix=Helix c = ${loop.c}|user=User path}: steering rates (body frame)" xlabel="t [s]" ylabel="steering rate [rad/s]">
    <series x="t" y="phidot1_meas" color="#1f77b4" title="wheel 1 measured"/>
    <series x="t" y="phidot2_meas" color="#d62728" title="wheel 2 measured"/>
    <series x="t" y="phidot3_meas" color="#2ca02c" title="wheel 3 measured"/>
    <series x="t" y="phidot1" style="cross" every="25" color="#1f77b4" title="wheel 1 reference (with compensation)"/>
    <series x="t" y="phidot2" style="cross" every="25" color="#d62728" title="wheel 2 reference (with compensation)"/>
    <series x="t" y="phidot3" style="cross" every="25" color="#2ca02c" title="wheel 3 reference (with compensation)"/>
  </figure>
  <figure id="fig_7_11" number="7.11" caption="${loop.path?line=Straight line|helix=Helix c = ${loop.c}|user=User path}: size" xlabel="t [s]" ylabel="l [m]">
    <series x="t" y="l" title="l (simulated)"/>
    <series x="t" y="l_ref" style="cross" every="25" title="l reference"/>
  </figure>
  <animation id="anim_7_3_line" kind="cobot" fps="30" speed="0.5"/>
</diagram>
