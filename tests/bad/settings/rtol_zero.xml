<?xml version="1.0"?>
<diagram name="rtol_zero" t_end="1" output_step="0.1" solver="cvode-bdf" rtol="0" atol="1e-8">
  <block id="x" type="Integrator" x0="1"/>
  <block id="g" type="Gain" k="-1"/>
  <connect from="x.out" to="g.in"/>
  <connect from="g.out" to="x.in"/>
  <log signal="x.out" name="x"/>
</diagram>
