<?xml version="1.0"?>
<!-- E-7.3H (SPEC 5.3): the prototype experiment on the helix a = 0.464 m, c = 1, in
     simulation: l_ref = 0.22 m; the robot starts at R0 = (0.4348, 0.1621, 0.3509) with
     l0 = 0.2 m, is pushed forward 0.4 m at 0.1 m/s and pulled back 0.4 m (SPEC P-8).
     G3 = +10: the printed -10 diverges (erratum ER-16). c = 1 is the reading that fits Fig. 7.15/7.16 (erratum ER-17, default);
     Figures 7.12-7.17. -->
<diagram name="exp_7_3_helix" title="E-7.3H: helix c = 1, closed loop" t_end="8" solver="cvode-bdf" rtol="1e-8" atol="1e-10"
         output_step="0.01">
  <!-- CVODE (BDF) integrates the continuous plant between the 1 ms sample hits of the
       controller; every hit is a stop time, so the hold values change exactly there. -->
  <subsystem id="loop" file="closed_loop_7_3.xml" path="helix" a="0.464" c="1" q0="[0.4348 0.1621 0.3509 0.2]"
             l_ref="0.22" G1="[50 50 50]" G2="[20 20 20]" G3="10" U1="0.1" U2="-0.1" t_switch="4"/>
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

  <figure id="fig_7_12" number="7.12" caption="${loop.path?line=Straight line|helix=Helix c = ${loop.c}|user=User path}: workspace path" xlabel="X [m]" ylabel="Y [m]" aspect="equal"
          note="solid: simulated robot centre; crosses: reference at s_hat; arrows: orientation theta (robot black, reference red)">
    <series x="X" y="Y" style="line" width="2" color="black" title="robot centre"/>
    <series x="X_ref" y="Y_ref" style="cross" every="20" color="#d62728" title="reference R(s_hat)"/>
    <arrows x="X" y="Y" dx="cos(theta)" dy="sin(theta)" scale="0.03" every="50" color="black" title="robot orientation"/>
    <arrows x="X_ref" y="Y_ref" dx="cos(theta_ref)" dy="sin(theta_ref)" scale="0.03" every="50" color="#d62728" title="reference orientation"/>
  </figure>
  <figure id="fig_7_13" number="7.13" caption="${loop.path?line=Straight line|helix=Helix c = ${loop.c}|user=User path}: wheel paths" xlabel="x [m]" ylabel="y [m]" aspect="equal" size="900x800"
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
  <figure id="fig_7_14" number="7.14" caption="${loop.path?line=Straight line|helix=Helix c = ${loop.c}|user=User path}: X, Y and theta" layout="3x1" size="900x950">
    <panel xlabel="t [s]" ylabel="X [m]"> <series x="t" y="X" title="X"/> <series x="t" y="X_ref" style="cross" every="40" title="X reference"/> </panel>
    <panel xlabel="t [s]" ylabel="Y [m]"> <series x="t" y="Y" title="Y"/> <series x="t" y="Y_ref" style="cross" every="40" title="Y reference"/> </panel>
    <panel xlabel="t [s]" ylabel="theta [rad]"> <series x="t" y="theta" title="theta"/> <series x="t" y="theta_ref" style="cross" every="40" title="theta reference"/> </panel>
  </figure>
  <figure id="fig_7_15" number="7.15" caption="${loop.path?line=Straight line|helix=Helix c = ${loop.c}|user=User path}: steering angles" layout="2x1" size="900x950"
          note="top: world frame; bottom: body frame (what the steering encoders measure)">
    <panel xlabel="t [s]" ylabel="world steering angle [rad]">
      <series x="t" y="phi1_world" color="#1f77b4" title="wheel 1"/>
      <series x="t" y="phi2_world" color="#d62728" title="wheel 2"/>
      <series x="t" y="phi3_world" color="#2ca02c" title="wheel 3"/>
      <series x="t" y="phi1_world_ref" style="cross" every="40" color="#1f77b4" title="wheel 1 reference"/>
      <series x="t" y="phi2_world_ref" style="cross" every="40" color="#d62728" title="wheel 2 reference"/>
      <series x="t" y="phi3_world_ref" style="cross" every="40" color="#2ca02c" title="wheel 3 reference"/>
    </panel>
    <panel xlabel="t [s]" ylabel="body-frame steering angle [rad]">
      <series x="t" y="phi1" color="#1f77b4" title="wheel 1"/>
      <series x="t" y="phi2" color="#d62728" title="wheel 2"/>
      <series x="t" y="phi3" color="#2ca02c" title="wheel 3"/>
      <series x="t" y="phi1_ref" style="cross" every="40" color="#1f77b4" title="wheel 1 reference"/>
      <series x="t" y="phi2_ref" style="cross" every="40" color="#d62728" title="wheel 2 reference"/>
      <series x="t" y="phi3_ref" style="cross" every="40" color="#2ca02c" title="wheel 3 reference"/>
    </panel>
  </figure>
  <figure id="fig_7_16" number="7.16" caption="${loop.path?line=Straight line|helix=Helix c = ${loop.c}|user=User path}: steering rates (body frame)" xlabel="t [s]" ylabel="steering rate [rad/s]">
    <series x="t" y="phidot1_meas" color="#1f77b4" title="wheel 1 measured"/>
    <series x="t" y="phidot2_meas" color="#d62728" title="wheel 2 measured"/>
    <series x="t" y="phidot3_meas" color="#2ca02c" title="wheel 3 measured"/>
    <series x="t" y="phidot1" style="cross" every="40" color="#1f77b4" title="wheel 1 reference (with compensation)"/>
    <series x="t" y="phidot2" style="cross" every="40" color="#d62728" title="wheel 2 reference (with compensation)"/>
    <series x="t" y="phidot3" style="cross" every="40" color="#2ca02c" title="wheel 3 reference (with compensation)"/>
  </figure>
  <figure id="fig_7_17" number="7.17" caption="${loop.path?line=Straight line|helix=Helix c = ${loop.c}|user=User path}: size" size="1100x650" note="pulled back after t = 4 s: the undamped law (6.5) retraces its oscillation as s runs backwards, so l falls back toward 0.20 m (SPEC: approaches 0.22)"
          xlabel="t [s]" ylabel="l [m]">
    <series x="t" y="l" title="l (simulated)"/>
    <series x="t" y="l_ref" style="cross" every="40" title="l reference"/>
  </figure>
  <animation id="anim_7_3_helix" kind="cobot" fps="30" speed="1"/>
</diagram>
