<?xml version="1.0"?>
<!-- Van der Pol oscillator  x'' - mu (1 - x^2) x' + x = 0  as two integrators and an Fcn. -->
<diagram name="van_der_pol" title="Van der Pol oscillator" t_end="20" solver="cvode-bdf"
         rtol="1e-8" atol="1e-10" output_step="0.01">
  <param name="mu" value="1"/>
  <block id="x1" type="Integrator" x0="2"/>
  <block id="x2" type="Integrator" x0="0"/>
  <block id="f"  type="Fcn" inputs="2" expr="mu*(1-u1^2)*u2-u1"/>
  <connect from="x2.out" to="x1.in"/>
  <connect from="x1.out" to="f.in1"/>
  <connect from="x2.out" to="f.in2"/>
  <connect from="f.out"  to="x2.in"/>
  <log signal="x1.out" name="x"/>
  <log signal="x2.out" name="v"/>
</diagram>
