<?xml version="1.0"?>
<!-- Fig. 6.2: simulation of the arc-length estimation (SPEC 4.8). The reference point moves
     along the path with s = U t; the "robot" is off the path by an error that decays
     exponentially, R_c = R(s) + e0 exp(-t / tau) (error shape stated in the dissertation;
     e0 and tau are SPEC proposal P-4). The estimator (6.1) = S-61 finds, once per sample, the
     arc length s_hat of the reference point nearest R_c and gives the reference there. -->
<diagram figure="6.2" title="Arc-length estimation simulation">
  <param name="U" value="0.5"/>                         <!-- [m/s] -->
  <param name="path" type="string" value="helix"/>
  <param name="a" value="0.464"/>
  <param name="c" value="1"/>
  <param name="e0" value="[0.05 -0.05 0.10]"/>          <!-- initial error [m, m, rad l_u] -->
  <param name="tau" value="1"/>                         <!-- decay time [s] -->
  <param name="period" value="0.001"/>                  <!-- estimator sample time [s] -->
  <param name="s0" value="0"/>                          <!-- initial estimate [m] -->
  <block id="arc" type="ArcLengthSource" U="U"/>
  <subsystem id="ref" file="fig_5_2_workspace_reference.xml" path="${path}" a="a" c="c"/>
  <block id="clock" type="Clock"/>
  <block id="error" type="Fcn" inputs="1"
         expr="e0[1]*exp(-u/tau), e0[2]*exp(-u/tau), e0[3]*exp(-u/tau)"/>
  <block id="robot" type="Sum" signs="++"/>
  <block id="est" type="ArcLengthEstimator" period="period" s0="s0" path="${path}" a="a" c="c"/>
  <connect from="arc.s" to="ref.s"/>
  <connect from="clock.out" to="error.in"/>
  <connect from="ref.R" to="robot.in1"/>
  <connect from="error.out" to="robot.in2"/>
  <connect from="robot.out" to="est.R_c"/>
  <outport name="s" from="arc.s"/>
  <outport name="R" from="ref.R"/>
  <outport name="R_c" from="robot.out"/>
  <outport name="s_hat" from="est.s_hat"/>
  <outport name="R_ref" from="est.R_ref"/>
</diagram>
