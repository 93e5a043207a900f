<?xml version="1.0"?>
<!-- Analysis of the Fig. 7.5 steering loop of one wheel (SPEC 4.13, S-77) as
     exp_7_3_line_steering_loop.xml runs it: the steering drive SteeringMotor is continuous, its
     angle is sampled every `period` as the Fig. 7.2 chain samples it (P-6), filtered by the
     discrete low-pass (exact for a held input, y[k+1] = y[k] + (1 - e^(-h/tau_f)) (u[k] - y[k]))
     and differentiated by the backward difference (y[k] - y[k-1]) / h. The PID is the
     experiment's (continuous unless `pid_period` > 0); it reads the held samples, so the
     command it gives the drive is held too when ki = kd = 0.

     The encoder's quantisation (Encoder + EncoderToAngle, a step of 2 pi / (N ratio) rad) is
     taken as the identity: a ZeroOrderHold samples the angle instead. The quantiser's slope is 0
     between its steps, which would cut the measurement out of the loop (L = 0), a loop that
     does not exist; for angles large against the step it is the identity plus a bounded error,
     which acts as measurement noise and does not change the loop's gain.

     Discrete loop transfer function, opened at the PID's input e (held over the period):
       L(z) = Z{ZOH[C(s) K / (s (tau s + 1))]} F(z) (K_ff + (z - 1) / (h z)),
       F(z) = g / (z - 1 + g),  g = 1 - e^(-h/tau_f)
     (report/analysis.h, steering_loop_sampled_hand).

     Operating point: the wheel at rest on its reference (command 0, inside the limits).
     `blocksim report` sets the gains, tau_f and the period to those of
     exp_7_3_line_steering_loop.xml; the defaults below are the same values. Not a
     dissertation figure. -->
<diagram name="analysis_7_5_steering_loop_sampled"
         title="Fig. 7.5 steering loop around the steering drive, sampled as the experiment runs it"
         t_end="1" solver="cvode-bdf" rtol="1e-10" atol="1e-12" output_step="0.01">
  <param name="K_ff" value="20"/>        <!-- angle-error gain [1/s] -->
  <param name="kp" value="5"/>
  <param name="ki" value="0"/>
  <param name="kd" value="0"/>
  <param name="n" value="100"/>          <!-- derivative filter [1/s] -->
  <param name="limit" value="10"/>       <!-- command limit [rad/s] -->
  <param name="pid_period" value="0"/>   <!-- 0: continuous PID (the experiment's) [s] -->
  <param name="motor_tau" value="0.02"/> <!-- steering drive time constant [s] -->
  <param name="motor_gain" value="1"/>   <!-- rad/s per unit command -->
  <param name="filter_tau" value="0.02"/> <!-- Fig. 7.2 low-pass time constant [s], P-6 -->
  <param name="period" value="0.001"/>   <!-- Fig. 7.2 sample time [s], P-6 -->
  <block id="phidot_ref" type="Constant" value="0"/>
  <block id="phi_ref" type="Constant" value="0"/>
  <subsystem id="loop" file="fig_7_5_steering_loop.xml" K_ff="K_ff" kp="kp" ki="ki" kd="kd"
             n="n" limit="limit" period="pid_period"/>
  <block id="motor" type="SteeringMotor" tau="motor_tau" gain="motor_gain" phi0="0"/>
  <block id="sample" type="ZeroOrderHold" period="period"/>
  <block id="lowpass" type="FirstOrder" tau="filter_tau" period="period" y0="input"/>
  <block id="rate" type="BackwardDifference" period="period"/>
  <connect from="motor.phi_c" to="sample.in"/>
  <connect from="sample.out" to="lowpass.in"/>
  <connect from="lowpass.out" to="rate.in"/>
  <connect from="phidot_ref.out" to="loop.phidot_ref"/>
  <connect from="phi_ref.out" to="loop.phi_ref"/>
  <connect from="lowpass.out" to="loop.phi_meas"/>
  <connect from="rate.out" to="loop.phidot_meas"/>
  <connect from="loop.cmd" to="motor.cmd"/>
  <log signal="loop.cmd" name="cmd"/>
  <log signal="motor.phi_c" name="phi_c"/>
  <log signal="lowpass.out" name="phi_f"/>
</diagram>
