<?xml version="1.0"?>
<!-- E-6.1 (SPEC 5.3): arc-length estimation with an exponentially decaying position error
     (Fig. 6.2, 6.3). Path, error amplitude and time constant are not given in the
     dissertation: SPEC proposal P-4 (helix a = 0.464 m, c = 1; e0 = [0.05, -0.05, 0.10];
     tau = 1 s; one helix turn, 13.853 s). The estimator runs every 1 ms from s_hat(0) = 0.
     No continuous states: the run steps from sample hit to sample hit. -->
<diagram name="exp_6_1_arc_length_estimation" title="E-6.1: arc-length estimation"
         t_end="2*pi*sqrt(a^2+c^2)/U" solver="cvode-bdf" rtol="1e-8" atol="1e-10"
         output_step="0.01">
  <param name="U" value="0.5"/>
  <param name="a" value="0.464"/>
  <param name="c" value="1"/>
  <subsystem id="sim" file="fig_6_2_arc_length_estimation.xml" U="U" a="a" c="c"
             e0="[0.05 -0.05 0.10]" tau="1"/>
  <block id="err" type="Sum" signs="+-"/>
  <connect from="sim.s_hat" to="err.in1"/>
  <connect from="sim.s" to="err.in2"/>
  <block id="Rc" type="Demux" outputs="3"/>
  <block id="Rr" type="Demux" outputs="3"/>
  <connect from="sim.R_c" to="Rc.in"/>
  <connect from="sim.R_ref" to="Rr.in"/>
  <log signal="sim.s" name="s"/>
  <log signal="sim.s_hat" name="s_hat"/>
  <log signal="err.out" name="s_hat_err"/>
  <log signal="Rc.out1" name="X"/>
  <log signal="Rc.out2" name="Y"/>
  <log signal="Rc.out3" name="theta"/>
  <log signal="Rr.out1" name="X_ref"/>
  <log signal="Rr.out2" name="Y_ref"/>
  <log signal="Rr.out3" name="theta_ref"/>

  <figure id="fig_6_3" number="6.3" caption="Arc-length estimation: off-reference motion and the estimated reference points"
          note="SPEC P-4 (${sim.path?helix=helix a = ${sim.a} m, c = ${sim.c}|line=straight line|user=user path}, e0 = [0.05, -0.05, 0.10], tau = 1 s); ticks: orientation"
          layout="1x2" size="1400x850">
    <panel xlabel="X [m]" ylabel="Y [m]" aspect="equal" legend="below">
      <series x="X" y="Y" style="line" color="black" title="robot R_c (off the path)"/>
      <series x="X" y="Y" style="circle" every="50" color="black" title="robot, every 0.5 s"/>
      <series x="X_ref" y="Y_ref" style="cross" every="50" color="#d62728" title="reference at s_hat, same instants"/>
      <arrows x="X" y="Y" dx="cos(theta)" dy="sin(theta)" scale="0.04" every="50" color="black" title="robot orientation"/>
      <arrows x="X_ref" y="Y_ref" dx="cos(theta_ref)" dy="sin(theta_ref)" scale="0.04" every="50" color="#d62728" title="reference orientation"/>
    </panel>
    <panel xlabel="t [s]" ylabel="s_hat - s [m]" y_range="[-0.01 0.08]">
      <series x="t" y="s_hat_err" style="line" title="s_hat - s"/>
    </panel>
  </figure>
</diagram>
