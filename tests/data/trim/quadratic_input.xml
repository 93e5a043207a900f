<?xml version="1.0"?>
<!-- x' = -x + u + u^2 / 2: the input's gain B = 1 + u depends on the operating point. -->
<diagram name="quadratic_input" t_end="1" solver="cvode-bdf" rtol="1e-10" atol="1e-12" output_step="0.1">
  <block id="u"  type="Constant" value="0"/>
  <block id="f"  type="Fcn" inputs="2" expr="-u2 + u1 + u1^2/2"/>
  <block id="x"  type="Integrator" x0="0"/>
  <connect from="u.out" to="f.in1"/>
  <connect from="x.out" to="f.in2"/>
  <connect from="f.out" to="x.in"/>
  <log signal="x.out" name="x"/>
</diagram>
