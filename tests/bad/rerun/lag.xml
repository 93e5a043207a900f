<?xml version="1.0"?>
<!-- A first-order lag y' = (K u - y) / T, trimmed to a fixed output and run from that point
     (the rerun cases of an operating point, run --initial OP.json). -->
<diagram name="lag" t_end="0.2" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <param name="T" value="0.5"/>
  <param name="K" value="4"/>
  <block id="u"  type="Constant" value="0"/>
  <block id="dy" type="Fcn" inputs="2" expr="(-u2 + K*u1) / T"/>
  <block id="y"  type="Integrator" x0="0"/>
  <connect from="u.out"  to="dy.in1"/>
  <connect from="y.out"  to="dy.in2"/>
  <connect from="dy.out" to="y.in"/>
  <log signal="y.out" name="y"/>
</diagram>
