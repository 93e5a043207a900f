<?xml version="1.0"?>
<!-- Fig. 7.5: steering inner loop of one wheel (SPEC 4.13): the steering-rate error plus a
     "feed-forward" gain on the wrapped steering-angle error,
       e = (phidot_ref^C - phidot_meas^C) + K_ff wrap(phi_ref^C - phi_meas^C)      S-77
     goes through a PID and a limiter to the steering drive. The angle reference is the
     integral of the commanded rate (SPEC 4.13 [I]). Gains, filter and limits are not given in
     the dissertation (ER-30); the defaults drive SteeringMotor (tau = 20 ms, gain 1) well.
     The PID clamps its integrator at the limiter's bounds (anti-windup). -->
<diagram figure="7.5" title="Steering inner loop (one wheel)">
  <param name="K_ff" value="20"/>       <!-- angle-error gain [1/s] -->
  <param name="kp" value="5"/>
  <param name="ki" value="0"/>
  <param name="kd" value="0"/>
  <param name="n" value="100"/>         <!-- derivative filter [1/s] -->
  <param name="limit" value="10"/>      <!-- command limit [rad/s] -->
  <param name="period" value="0"/>      <!-- 0: continuous PID; > 0: discrete [s] -->
  <inport name="phidot_ref"/>
  <inport name="phi_ref"/>
  <inport name="phi_meas"/>
  <inport name="phidot_meas"/>
  <block id="rate_err" type="Sum" signs="+-"/>
  <block id="angle_err" type="Sum" signs="+-"/>
  <block id="wrap" type="WrapAngle"/>
  <block id="ff" type="Gain" k="K_ff"/>
  <block id="e" type="Sum" signs="++"/>
  <block id="pid" type="Pid" kp="kp" ki="ki" kd="kd" n="n" lower="-limit" upper="limit"
         period="period"/>
  <block id="limiter" type="Saturation" lower="-limit" upper="limit"/>
  <connect from="phidot_ref" to="rate_err.in1"/>
  <connect from="phidot_meas" to="rate_err.in2"/>
  <connect from="phi_ref" to="angle_err.in1"/>
  <connect from="phi_meas" to="angle_err.in2"/>
  <connect from="angle_err.out" to="wrap.in"/>
  <connect from="wrap.out" to="ff.in"/>
  <connect from="rate_err.out" to="e.in1"/>
  <connect from="ff.out" to="e.in2"/>
  <connect from="e.out" to="pid.e"/>
  <connect from="pid.u" to="limiter.in"/>
  <outport name="cmd" from="limiter.out"/>
  <outport name="e" from="e.out"/>
</diagram>
