<?xml version="1.0"?>
<!-- 20 integrators of x' = 1 and one of 40 elements: no equilibrium, many states to report -->
<diagram name="many_drifts" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="one" type="Constant" value="1"/>
  <block id="ones" type="Constant" value="[1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1]"/>
  <block id="wide" type="Integrator" x0="0"/>
  <connect from="ones.out" to="wide.in"/>
  <block id="x1" type="Integrator" x0="0"/>
  <connect from="one.out" to="x1.in"/>
  <block id="x2" type="Integrator" x0="0"/>
  <connect from="one.out" to="x2.in"/>
  <block id="x3" type="Integrator" x0="0"/>
  <connect from="one.out" to="x3.in"/>
  <block id="x4" type="Integrator" x0="0"/>
  <connect from="one.out" to="x4.in"/>
  <block id="x5" type="Integrator" x0="0"/>
  <connect from="one.out" to="x5.in"/>
  <block id="x6" type="Integrator" x0="0"/>
  <connect from="one.out" to="x6.in"/>
  <block id="x7" type="Integrator" x0="0"/>
  <connect from="one.out" to="x7.in"/>
  <block id="x8" type="Integrator" x0="0"/>
  <connect from="one.out" to="x8.in"/>
  <block id="x9" type="Integrator" x0="0"/>
  <connect from="one.out" to="x9.in"/>
  <block id="x10" type="Integrator" x0="0"/>
  <connect from="one.out" to="x10.in"/>
  <block id="x11" type="Integrator" x0="0"/>
  <connect from="one.out" to="x11.in"/>
  <block id="x12" type="Integrator" x0="0"/>
  <connect from="one.out" to="x12.in"/>
  <block id="x13" type="Integrator" x0="0"/>
  <connect from="one.out" to="x13.in"/>
  <block id="x14" type="Integrator" x0="0"/>
  <connect from="one.out" to="x14.in"/>
  <block id="x15" type="Integrator" x0="0"/>
  <connect from="one.out" to="x15.in"/>
  <block id="x16" type="Integrator" x0="0"/>
  <connect from="one.out" to="x16.in"/>
  <block id="x17" type="Integrator" x0="0"/>
  <connect from="one.out" to="x17.in"/>
  <block id="x18" type="Integrator" x0="0"/>
  <connect from="one.out" to="x18.in"/>
  <block id="x19" type="Integrator" x0="0"/>
  <connect from="one.out" to="x19.in"/>
  <block id="x20" type="Integrator" x0="0"/>
  <connect from="one.out" to="x20.in"/>
</diagram>
