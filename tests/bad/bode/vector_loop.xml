<?xml version="1.0"?>
<!-- Two first-order loops carried by one vector signal: x' = -x + r, x of 2 elements. -->
<diagram name="vector_loop" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="r" type="Constant" value="[1 2]"/>
  <block id="e" type="Sum" signs="+-"/>
  <block id="x" type="Integrator" x0="[0 0]"/>
  <connect from="r.out" to="e.in1"/>
  <connect from="x.out" to="e.in2"/>
  <connect from="e.out" to="x.in"/>
</diagram>
