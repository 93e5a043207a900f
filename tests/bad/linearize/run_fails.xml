<?xml version="1.0"?>
<!-- x1' = 1 from -1, x2' = sqrt(-x1): NaN once x1 passes 0 (t = 1). -->
<diagram name="run_fails" t_end="3" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="one" type="Constant" value="1"/>
  <block id="x1"  type="Integrator" x0="-1"/>
  <block id="f"   type="Fcn" expr="sqrt(-u)"/>
  <block id="x2"  type="Integrator" x0="0"/>
  <connect from="one.out" to="x1.in"/>
  <connect from="x1.out"  to="f.in"/>
  <connect from="f.out"   to="x2.in"/>
</diagram>
