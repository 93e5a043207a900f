<?xml version="1.0"?>
<!-- Sweep fixture: x' = a x^2, x(0) = b, so x(t) = b / (1 - a b t) (closed form for the tests).
     With a b t_end < 1 the run completes; with a b > 1/t_end x escapes to infinity at
     t = 1/(a b) and the solver fails, so one grid holds completed and failed runs. -->
<diagram name="riccati" t_end="1" solver="cvode-bdf" rtol="1e-10" atol="1e-12" output_step="0.125">
  <param name="a" value="-1"/>
  <param name="b" value="1"/>
  <block id="x" type="Integrator" x0="b"/>
  <block id="sq" type="Fcn" inputs="1" expr="u^2"/>
  <block id="k" type="Gain" k="a"/>
  <connect from="x.out" to="sq.in"/>
  <connect from="sq.out" to="k.in"/>
  <connect from="k.out" to="x.in"/>
  <log signal="x.out" name="x"/>
  <log signal="sq.out" name="x_sq"/>
</diagram>
