<?xml version="1.0"?>
<diagram name="several_problems" t_end="0" output_step="-1" solver="cvode-bdf">
  <block id="x" type="Integrator" x0="1"/>
  <block id="g" type="Gain" k="-1"/>
  <connect from="x.out" to="g.in"/>
  <connect from="g.out" to="x.in"/>
  <log signal="x.out" name="x"/>
</diagram>
