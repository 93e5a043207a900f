<?xml version="1.0"?>
<!-- No equilibrium: x' = 1 + u^2 for every x and u. -->
<diagram name="drift" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="u"  type="Constant" value="0"/>
  <block id="f"  type="Fcn" expr="1 + u^2"/>
  <block id="x"  type="Integrator" x0="0"/>
  <connect from="u.out" to="f.in"/>
  <connect from="f.out" to="x.in"/>
  <log signal="x.out" name="x"/>
</diagram>
