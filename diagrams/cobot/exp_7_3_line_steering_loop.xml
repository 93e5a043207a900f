<?xml version="1.0"?>
<!-- E-7.3L with the steering inner loop of Fig. 7.5 instead of ideal steering: each wheel's
     body-frame angle is measured through the Fig. 7.2 chain (2000-count encoder behind 1:10,
     20 ms low-pass, backward difference at 1 ms) and a PID loop drives a first-order steering
     motor (tau = 20 ms). Encoder, filter, gains and motor are not given in the dissertation
     (ER-30): the values are proposals. It shows what Fig. 7.10 describes: measured rates are
     noisy and delayed by the filter, and follow the reference trend. -->
<diagram name="exp_7_3_line_steering_loop" title="E-7.3L with the Fig. 7.5 steering loop"
         t_end="4" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.01">
  <subsystem id="loop" file="closed_loop_7_3_steering_loop.xml" path="line" x0="0.464"
             q0="[0.4536 0.0113 0.0339 0.226]" l_ref="0.2" G3="10"/>
  <block id="R_split" type="Demux" outputs="3"/>
  <block id="cmd_split" type="Demux" outputs="3"/>
  <block id="meas_split" type="Demux" outputs="3"/>
  <block id="phi_split" type="Demux" outputs="3"/>
  <connect from="loop.R" to="R_split.in"/>
  <connect from="loop.phidot_c_cmd" to="cmd_split.in"/>
  <connect from="loop.phidot_c_meas" to="meas_split.in"/>
  <connect from="loop.phi_c" to="phi_split.in"/>
  <log signal="loop.s_hat" name="s_hat"/>
  <log signal="R_split.out1" name="X"/>
  <log signal="R_split.out2" name="Y"/>
  <log signal="R_split.out3" name="theta"/>
  <log signal="loop.l" name="l"/>
  <log signal="phi_split.out1" name="phi1"/>
  <log signal="phi_split.out2" name="phi2"/>
  <log signal="phi_split.out3" name="phi3"/>
  <log signal="cmd_split.out1" name="phidot1"/>
  <log signal="cmd_split.out2" name="phidot2"/>
  <log signal="cmd_split.out3" name="phidot3"/>
  <log signal="meas_split.out1" name="phidot1_meas"/>
  <log signal="meas_split.out2" name="phidot2_meas"/>
  <log signal="meas_split.out3" name="phidot3_meas"/>

  <figure id="fig_7_10_steering_loop" number="7.10 (loop)" caption="${loop.path?line=Straight line|helix=Helix c = ${loop.c}|user=User path} with the steering loop: steering rates (body frame)"
          note="measured through encoder + 20 ms low-pass + backward difference (proposals, ER-30)"
          xlabel="t [s]" ylabel="steering rate [rad/s]">
    <series x="t" y="phidot1_meas" color="#1f77b4" title="wheel 1 measured"/>
    <series x="t" y="phidot2_meas" color="#d62728" title="wheel 2 measured"/>
    <series x="t" y="phidot3_meas" color="#2ca02c" title="wheel 3 measured"/>
    <series x="t" y="phidot1" style="cross" every="20" color="#1f77b4" title="wheel 1 reference"/>
    <series x="t" y="phidot2" style="cross" every="20" color="#d62728" title="wheel 2 reference"/>
    <series x="t" y="phidot3" style="cross" every="20" color="#2ca02c" title="wheel 3 reference"/>
  </figure>
  <!-- The robot from above; phi{i} are the body-frame angles the encoders measure, drawn at
       theta + phi{i}. -->
  <animation id="anim_7_3_steering_loop" kind="cobot" fps="30" speed="0.5" phi="phi1 phi2 phi3"
             phi_frame="body"/>
</diagram>
