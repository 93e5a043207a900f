<?xml version="1.0"?>
<!-- Beyond the dissertation: the resize loop with the printed law (6.5) against the same run
     with a damping term. With (6.5) alone the size error obeys e'' + (G3/L^2) e = 0 in s: an
     undamped oscillation (SPEC 2.12, A.5; quarter period 0.497 m for G3 = 10). Adding
     (G4/L)(dE_ref - dE_c) gives e'' + (G4/L) e' + (G3/L^2) e = 0; G4 = 2 sqrt(G3) makes it
     critically damped. Both closed loops are E-7.3L (straight line, l0 = 0.226 m -> 0.2 m),
     pushed 2 m at 0.1 m/s so that the damped error settles. -->
<diagram name="exp_7_3_line_resize_damping" title="Resize error: printed law (6.5) vs damped"
         t_end="20" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.01">
  <param name="G3" value="10"/>
  <param name="G4" value="2*sqrt(G3)"/>
  <subsystem id="printed" file="closed_loop_7_3.xml" path="line" x0="0.464"
             q0="[0.4536 0.0113 0.0339 0.226]" l_ref="0.2" G3="G3" G4="0"/>
  <subsystem id="damped" file="closed_loop_7_3.xml" path="line" x0="0.464"
             q0="[0.4536 0.0113 0.0339 0.226]" l_ref="0.2" G3="G3" G4="G4"/>
  <block id="err_printed" type="Sum" signs="+-"/>
  <block id="err_damped" type="Sum" signs="+-"/>
  <connect from="printed.l" to="err_printed.in1"/>
  <connect from="printed.l_ref" to="err_printed.in2"/>
  <connect from="damped.l" to="err_damped.in1"/>
  <connect from="damped.l_ref" to="err_damped.in2"/>
  <log signal="printed.s_hat" name="s_hat"/>
  <log signal="printed.l" name="l_printed"/>
  <log signal="damped.l" name="l_damped"/>
  <log signal="err_printed.out" name="l_err_printed"/>
  <log signal="err_damped.out" name="l_err_damped"/>
  <log signal="printed.R" name="R_printed"/>
  <log signal="damped.R" name="R_damped"/>

  <figure id="fig_resize_damping" number="(new)" caption="Resize error l - l_ref: printed law (6.5) and with damping"
          note="E-7.3L pushed 2 m; damping G4 = 2 sqrt(G3) (critical), not in the dissertation"
          xlabel="distance pushed [m]" ylabel="l - l_ref [m]">
    <series x="0.1*t" y="l_err_printed" style="line" color="#d62728" title="printed (6.5), G3 = ${G3}"/>
    <series x="0.1*t" y="l_err_damped" style="line" color="#1f77b4" title="with damping, G4 = 2 sqrt(G3)"/>
    <series x="0.1*t" y="0.001" style="dotted" color="gray40" title="+-1 mm"/>
    <series x="0.1*t" y="-0.001" style="dotted" color="gray40"/>
  </figure>
  <!-- The two robots from above, the printed gains and the damped ones: their poses and sizes
       (no steering angles are logged: the wheels are drawn as contact points). -->
  <animation id="anim_7_3_printed" kind="cobot" fps="30" speed="2" X="R_printed[1]"
             Y="R_printed[2]" theta="R_printed[3]" l="l_printed" phi="none" reference="none"/>
  <animation id="anim_7_3_damped" kind="cobot" fps="30" speed="2" X="R_damped[1]"
             Y="R_damped[2]" theta="R_damped[3]" l="l_damped" phi="none" reference="none"/>
</diagram>
