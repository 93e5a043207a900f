<?xml version="1.0"?>
<!-- Fig. 5.5: wheel position from the steering rate, one wheel (SPEC 3.4, 4.5). The steering
     rate goes to the body frame (phidot^C = phidot - thetadot, S-67), is integrated to the
     body-frame steering angle (S-69), brought back to the world frame by adding the robot
     angle (S-70, reading of ER-26), turned into the rolling direction t = [cos phi, sin phi]
     ((5.63) = S-71), scaled by the wheel speed and integrated to the wheel position (S-72).
     Initial conditions (SPEC 3.4 [I]): phi(0) = atan2(t_i) of the reference at s = 0 and
     r(0) = L_i(R(0), E_i(0)), read at t0 through the integrators' x0 ports. -->
<diagram figure="5.5" title="Wheel position from the steering rate (one wheel)">
  <inport name="phi_dot"/>     <!-- world steering rate [rad/s] -->
  <inport name="theta_dot"/>   <!-- robot angular rate [rad/s] -->
  <inport name="theta"/>       <!-- robot angle [rad] -->
  <inport name="u"/>           <!-- wheel speed [m/s] -->
  <inport name="phi0"/>        <!-- initial world steering angle [rad] (used at t0) -->
  <inport name="r0"/>          <!-- initial wheel position [m] (used at t0) -->
  <block id="to_body" type="Sum" signs="+-"/>
  <block id="ic" type="Sum" signs="+-"/>
  <block id="phi_c" type="Integrator" x0="port"/>
  <block id="to_world" type="Sum" signs="++"/>
  <block id="tangent" type="Fcn" inputs="1" expr="cos(u), sin(u)"/>
  <block id="vel" type="Product" ops="**"/>
  <block id="pos" type="Integrator" x0="port"/>
  <block id="acc" type="Derivative"/>
  <connect from="phi_dot" to="to_body.in1"/>
  <connect from="theta_dot" to="to_body.in2"/>
  <connect from="phi0" to="ic.in1"/>
  <connect from="theta" to="ic.in2"/>
  <connect from="to_body.out" to="phi_c.in"/>
  <connect from="ic.out" to="phi_c.x0"/>
  <connect from="phi_c.out" to="to_world.in1"/>
  <connect from="theta" to="to_world.in2"/>
  <connect from="to_world.out" to="tangent.in"/>
  <connect from="u" to="vel.in1"/>
  <connect from="tangent.out" to="vel.in2"/>
  <connect from="vel.out" to="pos.in"/>
  <connect from="r0" to="pos.x0"/>
  <connect from="vel.out" to="acc.in"/>
  <outport name="phi" from="to_world.out"/>
  <outport name="phi_c" from="phi_c.out"/>
  <outport name="t" from="tangent.out"/>
  <outport name="rdot" from="vel.out"/>
  <outport name="r" from="pos.out"/>
  <outport name="rddot" from="acc.out"/>
</diagram>
