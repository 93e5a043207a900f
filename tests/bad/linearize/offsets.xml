<?xml version="1.0"?>
<!-- tests/data/bode/sampled_pi.xml with the controller sampling half a period after the hold:
     the plant sees the old command for the first half of each period, the new one for the
     second; a model stepping from one sampling instant to the next cannot state that. -->
<diagram name="offsets" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="r"     type="Constant" value="0"/>
  <block id="ys"    type="ZeroOrderHold" period="0.1"/>
  <block id="e"     type="Sum" signs="+-"/>
  <block id="c"     type="DiscreteTransferFcn" num="[0.8 -0.6]" den="[1 -1]" period="0.1" offset="0.05"/>
  <block id="plant" type="TransferFcn" num="[1]" den="[1 1]"/>
  <connect from="plant.out" to="ys.in"/>
  <connect from="r.out"     to="e.in1"/>
  <connect from="ys.out"    to="e.in2"/>
  <connect from="e.out"     to="c.in"/>
  <connect from="c.out"     to="plant.in"/>
</diagram>
