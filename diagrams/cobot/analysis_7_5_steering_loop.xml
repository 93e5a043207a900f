<?xml version="1.0"?>
<!-- Analysis of the Fig. 7.5 steering loop of one wheel (SPEC 4.13, S-77), closed around the
     steering drive SteeringMotor (tau omega' = K cmd - omega, phi_c' = omega) with ideal
     measurement: the loop reads the motor's angle and rate directly (the Fig. 7.2 encoder,
     low-pass and difference of the experiments are left out, so that the loop is the
     continuous one whose L(s) is written by hand below). The PID is continuous (period 0).

     Loop transfer function, opened at the command cmd (negative feedback, references fixed):
       e = (phidot_ref - omega) + K_ff (phi_ref - phi_c),  omega = K cmd / (tau s + 1),
       phi_c = omega / s,  cmd = C(s) e,  C(s) = kp + ki/s + kd n s/(s + n)
       L(s) = C(s) K (s + K_ff) / (s (tau s + 1))

     The operating point is the wheel at rest on its reference (phi_ref = phi_c = 0, rates 0):
     the command is 0, inside the limiter's bounds, so the linearization is that of the
     unsaturated loop. `blocksim report` sets the gains to those of
     exp_7_3_line_steering_loop.xml; the defaults below are the same values. Not a
     dissertation figure. -->
<diagram name="analysis_7_5_steering_loop" title="Fig. 7.5 steering loop around the steering drive"
         t_end="1" solver="cvode-bdf" rtol="1e-10" atol="1e-12" output_step="0.01">
  <param name="K_ff" value="20"/>        <!-- angle-error gain [1/s] -->
  <param name="kp" value="5"/>
  <param name="ki" value="0"/>
  <param name="kd" value="0"/>
  <param name="n" value="100"/>          <!-- derivative filter [1/s] -->
  <param name="limit" value="10"/>       <!-- command limit [rad/s] -->
  <param name="motor_tau" value="0.02"/> <!-- steering drive time constant [s] -->
  <param name="motor_gain" value="1"/>   <!-- rad/s per unit command -->
  <block id="phidot_ref" type="Constant" value="0"/>
  <block id="phi_ref" type="Constant" value="0"/>
  <subsystem id="loop" file="fig_7_5_steering_loop.xml" K_ff="K_ff" kp="kp" ki="ki" kd="kd"
             n="n" limit="limit" period="0"/>
  <block id="motor" type="SteeringMotor" tau="motor_tau" gain="motor_gain" phi0="0"/>
  <connect from="phidot_ref.out" to="loop.phidot_ref"/>
  <connect from="phi_ref.out" to="loop.phi_ref"/>
  <connect from="motor.phi_c" to="loop.phi_meas"/>
  <connect from="motor.omega" to="loop.phidot_meas"/>
  <connect from="loop.cmd" to="motor.cmd"/>
  <log signal="loop.cmd" name="cmd"/>
  <log signal="motor.phi_c" name="phi_c"/>
  <log signal="motor.omega" name="omega"/>
</diagram>
