<?xml version="1.0"?>
<!-- A first-order loop: x' = -x + r; spare reads r and feeds nothing. -->
<diagram name="loop" t_end="2" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="r" type="Constant" value="1"/>
  <block id="e" type="Sum" signs="+-"/>
  <block id="x" type="Integrator" x0="0"/>
  <block id="spare" type="Gain" k="2"/>
  <connect from="r.out" to="e.in1"/>
  <connect from="r.out" to="spare.in"/>
  <connect from="x.out" to="e.in2"/>
  <connect from="e.out" to="x.in"/>
</diagram>
