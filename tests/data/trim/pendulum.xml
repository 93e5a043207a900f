<?xml version="1.0"?>
<!-- A damped pendulum driven by a torque tau: m l^2 theta'' = -m g l sin(theta) - b theta' + tau. -->
<diagram name="pendulum" t_end="2" solver="cvode-bdf" rtol="1e-10" atol="1e-12" output_step="0.05">
  <param name="m" value="0.5"/>
  <param name="l" value="0.8"/>
  <param name="g" value="9.81"/>
  <param name="b" value="0.2"/>
  <block id="tau"   type="Constant" value="0"/>
  <block id="acc"   type="Fcn" inputs="3" expr="(u1 - b*u2 - m*g*l*sin(u3)) / (m*l^2)"/>
  <block id="omega" type="Integrator" x0="0"/>
  <block id="theta" type="Integrator" x0="0.3"/>
  <connect from="tau.out"   to="acc.in1"/>
  <connect from="omega.out" to="acc.in2"/>
  <connect from="theta.out" to="acc.in3"/>
  <connect from="acc.out"   to="omega.in"/>
  <connect from="omega.out" to="theta.in"/>
  <log signal="theta.out" name="theta"/>
  <log signal="omega.out" name="omega"/>
</diagram>
