<?xml version="1.0"?>
<!-- 2e8 output rows of t and x (1 ms for 2e5 s): a CSV of up to 1e10 bytes, which fits on a
     large disk but not under the default output cap. -->
<diagram name="rows_2e8" t_end="2e5" solver="rk4" step="0.001" output_step="0.001">
  <block id="x" type="Integrator" x0="1"/>
  <block id="g" type="Gain" k="-1"/>
  <connect from="x.out" to="g.in"/>
  <connect from="g.out" to="x.in"/>
  <log signal="x.out" name="x"/>
</diagram>
