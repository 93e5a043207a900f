<?xml version="1.0"?>
<diagram name="t_end_negative" t_end="-1" output_step="0.1" solver="rk4" step="0.1">
  <block id="x" type="Integrator" x0="1"/>
  <block id="g" type="Gain" k="-1"/>
  <connect from="x.out" to="g.in"/>
  <connect from="g.out" to="x.in"/>
  <log signal="x.out" name="x"/>
</diagram>
