<?xml version="1.0"?>
<!-- E-5.4.2 (SPEC 5.3): helix a = 0.464 m, c = 1 with the size forced by the swash-plate
     mechanism (Fig. 5.17): beta(s) = 0.1 sin(3 s) + 0.2 rad (units: ER-11 reading A), l = l(beta)
     (3.5); one helix turn (P-5). Figures 5.17-5.20. -->
<diagram name="exp_5_4_2_helix_forced_resize" title="E-5.4.2: helix with resize forced by the swash plate" t_end="2*pi*sqrt(a^2+c^2)/U" solver="rk4" step="0.001" output_step="0.01">
  <!-- Solver: fixed-step RK4 at 1 ms (Simulink ode4, SPEC P-11); the wheel path integrated
       from the steering rate then matches the reference wheel path to ~1e-11 m. -->
  <param name="U" value="0.5"/>
  <param name="a" value="0.464"/>
  <param name="c" value="1"/>
  <subsystem id="ws" file="fig_5_2_workspace_reference.xml" path="helix" a="a" c="c"/>
  <subsystem id="rs" file="fig_5_17_forced_resize_reference.xml"/>
  <subsystem id="kin" file="fig_5_1_kinematics.xml"/>
  <block id="arc" type="ArcLengthSource" U="U"/>
  <connect from="arc.s" to="ws.s"/>
  <connect from="arc.s" to="rs.s"/>
  <connect from="arc.U" to="kin.U"/>
  <connect from="ws.R" to="kin.R"/>
  <connect from="ws.T" to="kin.T"/>
  <connect from="ws.kN" to="kin.kN"/>
  <connect from="rs.E1" to="kin.E1"/> <connect from="rs.dE1" to="kin.dE1"/> <connect from="rs.ddE1" to="kin.ddE1"/>
  <connect from="rs.E2" to="kin.E2"/> <connect from="rs.dE2" to="kin.dE2"/> <connect from="rs.ddE2" to="kin.ddE2"/>
  <connect from="rs.E3" to="kin.E3"/> <connect from="rs.dE3" to="kin.dE3"/> <connect from="rs.ddE3" to="kin.ddE3"/>
  <!-- logged columns (contract: s, X, Y, theta, phi{i}, phi{i}_ref, phidot{i}, u{i}, x{i},
       y{i}, x{i}_ref, y{i}_ref, l{i}; the rest are for the figures) -->
  <log signal="arc.s" name="s"/>
  <log signal="arc.U" name="U"/>
  <log signal="kin.X" name="X"/>
  <log signal="kin.Y" name="Y"/>
  <log signal="kin.theta" name="theta"/>
  <log signal="kin.theta_dot" name="theta_dot"/>
  <log signal="kin.phi1" name="phi1"/>
  <log signal="kin.phi1_ref" name="phi1_ref"/>
  <log signal="kin.phi1_c" name="phi1_c"/>
  <log signal="kin.phi1_atan2" name="phi1_atan2"/>
  <log signal="kin.phidot1" name="phidot1"/>
  <log signal="kin.u1" name="u1"/>
  <log signal="kin.x1" name="x1"/>
  <log signal="kin.y1" name="y1"/>
  <log signal="kin.x1_ref" name="x1_ref"/>
  <log signal="kin.y1_ref" name="y1_ref"/>
  <log signal="kin.l1" name="l1"/>
  <log signal="rs.E1" name="E1"/>
  <log signal="rs.dE1" name="dE1"/>
  <log signal="kin.phi2" name="phi2"/>
  <log signal="kin.phi2_ref" name="phi2_ref"/>
  <log signal="kin.phi2_c" name="phi2_c"/>
  <log signal="kin.phi2_atan2" name="phi2_atan2"/>
  <log signal="kin.phidot2" name="phidot2"/>
  <log signal="kin.u2" name="u2"/>
  <log signal="kin.x2" name="x2"/>
  <log signal="kin.y2" name="y2"/>
  <log signal="kin.x2_ref" name="x2_ref"/>
  <log signal="kin.y2_ref" name="y2_ref"/>
  <log signal="kin.l2" name="l2"/>
  <log signal="rs.E2" name="E2"/>
  <log signal="rs.dE2" name="dE2"/>
  <log signal="kin.phi3" name="phi3"/>
  <log signal="kin.phi3_ref" name="phi3_ref"/>
  <log signal="kin.phi3_c" name="phi3_c"/>
  <log signal="kin.phi3_atan2" name="phi3_atan2"/>
  <log signal="kin.phidot3" name="phidot3"/>
  <log signal="kin.u3" name="u3"/>
  <log signal="kin.x3" name="x3"/>
  <log signal="kin.y3" name="y3"/>
  <log signal="kin.x3_ref" name="x3_ref"/>
  <log signal="kin.y3_ref" name="y3_ref"/>
  <log signal="kin.l3" name="l3"/>
  <log signal="rs.E3" name="E3"/>
  <log signal="rs.dE3" name="dE3"/>
  <log signal="rs.beta" name="beta"/>
  <log signal="rs.dbeta" name="dbeta"/>
  <log signal="rs.ddbeta" name="ddbeta"/>
  <log signal="rs.l" name="l"/>
  <log signal="rs.dl" name="dl"/>
  <log signal="rs.ddl" name="ddl"/>

  <figure id="fig_5_17" number="5.17" caption="Forced-resize reference generator: disc angle and size" layout="2x1" size="900x800"
          note="signals of the generator block diagram; units of (5.70) per erratum ER-11 (reading A)">
    <panel xlabel="s [m]" ylabel="beta [rad], beta' [rad/m], beta'' [rad/m^2]">
      <series x="s" y="beta" title="beta"/>
      <series x="s" y="dbeta" style="dashed" title="dbeta/ds"/>
      <series x="s" y="ddbeta" style="dotted" title="d2beta/ds2"/>
    </panel>
    <panel xlabel="s [m]" ylabel="l [m], l' [-], l'' [1/m]">
      <series x="s" y="l" title="l(beta)"/>
      <series x="s" y="dl" style="dashed" title="dl/ds"/>
      <series x="s" y="ddl" style="dotted" title="d2l/ds2"/>
    </panel>
  </figure>
  <figure id="fig_5_18" number="5.18" caption="${ws.path?line=Straight line|helix=Helix|user=User path} with forced resize: centre and wheel paths" note="crosses: reference wheel positions; arrows: wheel tangents; dashed: robot outline"
          xlabel="x [m]" ylabel="y [m]" aspect="equal" size="900x800">
    <series x="X" y="Y" style="line" width="3" color="black" title="centre [X, Y]"/>
    <series x="x1" y="y1" style="line" color="#1f77b4" title="wheel 1 (integrated)"/>
    <series x="x2" y="y2" style="line" color="#d62728" title="wheel 2 (integrated)"/>
    <series x="x3" y="y3" style="line" color="#2ca02c" title="wheel 3 (integrated)"/>
    <series x="x1_ref" y="y1_ref" style="cross" every="25" color="#1f77b4" title="wheel 1 reference"/>
    <series x="x2_ref" y="y2_ref" style="cross" every="25" color="#d62728" title="wheel 2 reference"/>
    <series x="x3_ref" y="y3_ref" style="cross" every="25" color="#2ca02c" title="wheel 3 reference"/>
    <arrows x="x1" y="y1" dx="cos(phi1)" dy="sin(phi1)" scale="0.05" every="100" color="#1f77b4" title="wheel tangents"/>
    <arrows x="x2" y="y2" dx="cos(phi2)" dy="sin(phi2)" scale="0.05" every="100" color="#d62728"/>
    <arrows x="x3" y="y3" dx="cos(phi3)" dy="sin(phi3)" scale="0.05" every="100" color="#2ca02c"/>
    <polygon x="x1 x2 x3" y="y1 y2 y3" every="200" style="dashed" color="gray40" title="robot outline"/>
  </figure>
  <figure id="fig_5_19" number="5.19" caption="${ws.path?line=Straight line|helix=Helix|user=User path} with forced resize: steering angles" layout="2x1" size="900x900">
    <panel xlabel="s [m]" ylabel="world steering angle [rad]">
      <series x="s" y="phi1" style="line" color="#1f77b4" title="phi1 integrated"/>
      <series x="s" y="phi2" style="line" color="#d62728" title="phi2 integrated"/>
      <series x="s" y="phi3" style="line" color="#2ca02c" title="phi3 integrated"/>
      <series x="s" y="phi1_atan2" style="dashed" color="#1f77b4" title="phi1 atan2"/>
      <series x="s" y="phi2_atan2" style="dashed" color="#d62728" title="phi2 atan2"/>
      <series x="s" y="phi3_atan2" style="dashed" color="#2ca02c" title="phi3 atan2"/>
      <series x="s" y="phi1_ref" style="cross" every="25" color="#1f77b4" title="phi1 unwrapped atan2"/>
      <series x="s" y="phi2_ref" style="cross" every="25" color="#d62728" title="phi2 unwrapped atan2"/>
      <series x="s" y="phi3_ref" style="cross" every="25" color="#2ca02c" title="phi3 unwrapped atan2"/>
    </panel>
    <panel xlabel="s [m]" ylabel="body-frame steering angle [rad]">
      <series x="s" y="phi1_c" style="line" color="#1f77b4" title="phi1^C body frame"/>
      <series x="s" y="phi2_c" style="line" color="#d62728" title="phi2^C body frame"/>
      <series x="s" y="phi3_c" style="line" color="#2ca02c" title="phi3^C body frame"/>
    </panel>
  </figure>
  <figure id="fig_5_20" number="5.20" caption="${ws.path?line=Straight line|helix=Helix|user=User path} with forced resize: wheel distances l_i"
          note="l1, l2 and l3 coincide (equal to 1e-14 m): the three wheels are resized alike, so one line shows all three"
          xlabel="s [m]" ylabel="l_i [m]">
    <series x="s" y="l1" style="line" color="#1f77b4" title="l1 = |r1 - [X,Y]| (simulated)"/>
    <series x="s" y="l2" style="line" color="#d62728" title="l2 = |r2 - [X,Y]| (simulated)"/>
    <series x="s" y="l3" style="line" color="#2ca02c" title="l3 = |r3 - [X,Y]| (simulated)"/>
    <series x="s" y="E1[1]" style="cross" every="40" color="#1f77b4" title="l1 reference"/>
    <series x="s" y="E2[1]" style="cross" every="40" color="#d62728" title="l2 reference"/>
    <series x="s" y="E3[1]" style="cross" every="40" color="#2ca02c" title="l3 reference"/>
  </figure>
  <animation id="anim_5_4_2" kind="cobot" fps="30" speed="1"/>
</diagram>
