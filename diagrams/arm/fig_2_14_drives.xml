<?xml version="1.0"?>
<!-- Doc B Fig. 2.14, the "operate" part (SPEC 4.14, 8.5): motor driver -> motor dynamics, per
     axis. Motor driver: a joint position loop, e = q_ref - q, u = Kp e (the library's Pid,
     element-wise over the six axes); motor: JointMotor, q' = sat(u, v_max) with the SPEC 8.6
     axis speeds (provisional). Doc B gives no drive data: the P loop and the ideal rate source
     are proposals; the robot dynamics box of Fig. 2.14 is not modelled (rigid arm).
     Closed-loop bandwidth of each axis (below the speed limit): Kp [rad/s]. Included by
     fig_2_14_kuka_pipeline.xml and exp_2_6_joint_quintic.xml. -->
<diagram title="Fig. 2.14 drives: joint position loop and motor per axis">
  <param name="kp" value="50"/>                              <!-- [1/s] -->
  <param name="v_max" value="[100 100 100 154 167 251]"/>    <!-- [deg/s], SPEC 8.6 -->
  <param name="q_start" value="[0 -90 90 0 0 0]"/>           <!-- initial axis values [deg] -->
  <inport name="q_ref"/>
  <block id="e" type="Sum" signs="+-"/>
  <block id="pid" type="Pid" kp="kp"/>
  <block id="motor" type="JointMotor" order="1" angles="deg" v_max="v_max" q0="q_start"/>
  <connect from="q_ref" to="e.in1"/>
  <connect from="motor.q" to="e.in2"/>
  <connect from="e.out" to="pid.e"/>
  <connect from="pid.u" to="motor.u"/>
  <outport name="q" from="motor.q"/>
  <outport name="qd" from="motor.qd"/>
</diagram>
