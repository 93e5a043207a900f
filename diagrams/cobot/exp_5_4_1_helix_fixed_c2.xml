<?xml version="1.0"?>
<!-- E-5.4.1 (SPEC 5.3): helix (5.67)-(5.69) with a = 0.464 m, c = 2, fixed size l = 0.2 m;
     one helix turn s_end = 2 pi sqrt(a^2 + c^2) (SPEC P-5, Appendix C.1). Figures 5.15-5.16. -->
<diagram name="exp_5_4_1_helix_fixed_c2" title="E-5.4.1: helix, fixed size, c = 2" t_end="2*pi*sqrt(a^2+c^2)/U" solver="rk4" step="0.001" output_step="0.01">
  <!-- Solver: fixed-step RK4 at 1 ms (Simulink ode4, SPEC P-11); the wheel path integrated
       from the steering rate then matches the reference wheel path to ~1e-11 m. -->
  <param name="U" value="0.5"/>
  <param name="a" value="0.464"/>
  <param name="c" value="2"/>
  <param name="l0" value="0.2"/>
  <subsystem id="ws" file="fig_5_2_workspace_reference.xml" path="helix" a="a" c="c"/>
  <subsystem id="rs" file="fig_5_3_resize_reference.xml" l0="l0"/>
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
  <log signal="ws.T" name="T"/>
  <log signal="ws.kN" name="kN"/>
  <log signal="ws.R" name="R"/>

  <figure id="fig_5_15" number="5.15" caption="${ws.path?helix=Helix, fixed size, c = ${ws.c}|line=Straight line, fixed size|user=User path, fixed size}: centre and wheel paths" note="crosses: reference wheel positions; arrows: wheel tangents; dashed: robot outline"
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
  <figure id="fig_5_16" number="5.16" caption="${ws.path?helix=Helix, fixed size, c = ${ws.c}|line=Straight line, fixed size|user=User path, fixed size}: steering angles"
          xlabel="s [m]" ylabel="world steering angle [rad]">
    <series x="s" y="phi1" style="line" color="#1f77b4" title="phi1 integrated"/>
    <series x="s" y="phi2" style="line" color="#d62728" title="phi2 integrated"/>
    <series x="s" y="phi3" style="line" color="#2ca02c" title="phi3 integrated"/>
    <series x="s" y="phi1_atan2" style="dashed" color="#1f77b4" title="phi1 atan2"/>
    <series x="s" y="phi2_atan2" style="dashed" color="#d62728" title="phi2 atan2"/>
    <series x="s" y="phi3_atan2" style="dashed" color="#2ca02c" title="phi3 atan2"/>
    <series x="s" y="phi1_ref" style="cross" every="40" color="#1f77b4" title="phi1 unwrapped atan2"/>
    <series x="s" y="phi2_ref" style="cross" every="40" color="#d62728" title="phi2 unwrapped atan2"/>
    <series x="s" y="phi3_ref" style="cross" every="40" color="#2ca02c" title="phi3 unwrapped atan2"/>
  </figure>
  <animation id="anim_5_4_1_c2" kind="cobot" fps="30" speed="2"/>
</diagram>
