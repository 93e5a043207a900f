<?xml version="1.0"?>
<!-- The Van der Pol oscillator for 1e6 s with a 1 ms fixed step: far longer than the case lets
     it run, so the case's signal stops it; one row per 1000 s keeps the log small. -->
<diagram name="long_run" t_end="1e6" solver="rk4" step="0.001" output_step="1000">
  <block id="x1" type="Integrator" x0="2"/>
  <block id="x2" type="Integrator" x0="0"/>
  <block id="f"  type="Fcn" inputs="2" expr="(1-u1^2)*u2-u1"/>
  <connect from="x2.out" to="x1.in"/>
  <connect from="x1.out" to="f.in1"/>
  <connect from="x2.out" to="f.in2"/>
  <connect from="f.out"  to="x2.in"/>
  <log signal="x1.out" name="x"/>
</diagram>
