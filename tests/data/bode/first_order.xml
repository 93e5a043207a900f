<?xml version="1.0"?>
<!-- A unity negative-feedback loop around L(s) = K / (s + 1): no phase crossover ever (GM
     infinite); a gain crossover at sqrt(K^2 - 1) only when K > 1. -->
<diagram name="first_order" t_end="5" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <param name="K" value="0.5"/>
  <block id="r" type="Constant" value="0"/>
  <block id="e" type="Sum" signs="+-"/>
  <block id="g" type="TransferFcn" num="[K]" den="[1 1]"/>
  <connect from="r.out" to="e.in1"/>
  <connect from="g.out" to="e.in2"/>
  <connect from="e.out" to="g.in"/>
</diagram>
