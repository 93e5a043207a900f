<?xml version="1.0"?>
<!-- Analysis of the Fig. 7.5 steering loop of one wheel (SPEC 4.13, S-77) as
     analysis_7_5_steering_loop.xml, but measured through the first-order low-pass of Fig. 7.2
     (P-6) made continuous: the loop reads the filtered angle f, tau_f f' = phi_c - f, and its
     rate f' = (phi_c - f)/tau_f, exactly (the encoder's quantisation and the 1 ms sampling and
     backward difference of the experiments are left out). The PID is continuous (period 0).

     Loop transfer function, opened at the command (references held):
       L_f(s) = L(s) / (tau_f s + 1),
       L(s) = C(s) K (s + K_ff) / (s (tau s + 1)),  C(s) = kp + ki/s + kd n s/(s + n)

     Operating point: the wheel at rest on its reference (command 0, inside the limits).
     `blocksim report` sets the gains and tau_f to those of exp_7_3_line_steering_loop.xml; the
     defaults below are the same values. Not a dissertation figure. -->
<diagram name="analysis_7_5_steering_loop_lowpass"
         title="Fig. 7.5 steering loop around the steering drive, measured through the low-pass"
         t_end="1" solver="cvode-bdf" rtol="1e-10" atol="1e-12" output_step="0.01">
  <param name="K_ff" value="20"/>        <!-- angle-error gain [1/s] -->
  <param name="kp" value="5"/>
  <param name="ki" value="0"/>
  <param name="kd" value="0"/>
  <param name="n" value="100"/>          <!-- derivative filter [1/s] -->
  <param name="limit" value="10"/>       <!-- command limit [rad/s] -->
  <param name="motor_tau" value="0.02"/> <!-- steering drive time constant [s] -->
  <param name="motor_gain" value="1"/>   <!-- rad/s per unit command -->
  <param name="filter_tau" value="0.02"/> <!-- Fig. 7.2 low-pass time constant [s], P-6 -->
  <block id="phidot_ref" type="Constant" value="0"/>
  <block id="phi_ref" type="Constant" value="0"/>
  <subsystem id="loop" file="fig_7_5_steering_loop.xml" K_ff="K_ff" kp="kp" ki="ki" kd="kd"
             n="n" limit="limit" period="0"/>
  <block id="motor" type="SteeringMotor" tau="motor_tau" gain="motor_gain" phi0="0"/>
  <block id="lowpass" type="FirstOrder" tau="filter_tau"/>
  <block id="residual" type="Sum" signs="+-"/>
  <block id="rate" type="Gain" k="1/filter_tau"/>
  <connect from="motor.phi_c" to="lowpass.in"/>
  <connect from="motor.phi_c" to="residual.in1"/>
  <connect from="lowpass.out" to="residual.in2"/>
  <connect from="residual.out" to="rate.in"/>
  <connect from="phidot_ref.out" to="loop.phidot_ref"/>
  <connect from="phi_ref.out" to="loop.phi_ref"/>
  <connect from="lowpass.out" to="loop.phi_meas"/>
  <connect from="rate.out" to="loop.phidot_meas"/>
  <connect from="loop.cmd" to="motor.cmd"/>
  <log signal="loop.cmd" name="cmd"/>
  <log signal="motor.phi_c" name="phi_c"/>
  <log signal="lowpass.out" name="phi_f"/>
</diagram>
