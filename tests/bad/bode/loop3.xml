<?xml version="1.0"?>
<!-- A unity negative-feedback loop around L(s) = K / (s (s + 1) (s + 2)): the error e = r - y
     drives the plant g; opening the loop at e.out (or g.out) gives L. -->
<diagram name="loop3" t_end="5" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <param name="K" value="2"/>
  <block id="r" type="Constant" value="0"/>
  <block id="e" type="Sum" signs="+-"/>
  <block id="g" type="TransferFcn" num="[K]" den="[1 3 2 0]"/>
  <connect from="r.out" to="e.in1"/>
  <connect from="g.out" to="e.in2"/>
  <connect from="e.out" to="g.in"/>
</diagram>
