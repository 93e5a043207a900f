<?xml version="1.0"?>
<!-- x' = x^2, x(0) = 1: x = 1/(1 - t) escapes to infinity at t = 1, so the solver must fail
     before t_end = 2 and report it. -->
<diagram name="blowup" t_end="2" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="x" type="Integrator" x0="1"/>
  <block id="sq" type="Fcn" inputs="1" expr="u^2"/>
  <connect from="x.out" to="sq.in"/>
  <connect from="sq.out" to="x.in"/>
  <log signal="x.out" name="x"/>
</diagram>
