<!-- A continuous plant 1/(s + 1) under a sampled controller (sample time 0.1 s): r -> e = r - y
     -> Gain 2 -> UnitDelay c -> plant -> y. Its discrete model at the base rate: the plant
     discretised with a zero-order hold (cont2discrete), closed through 2 z^-1.
     tests/engine/linearize_linear_test.cpp. -->
<diagram name="sampled_loop" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="r"     type="Constant" value="0"/>
  <block id="e"     type="Sum" signs="+-"/>
  <block id="k"     type="Gain" k="2"/>
  <block id="c"     type="UnitDelay" x0="0" period="0.1"/>
  <block id="plant" type="TransferFcn" num="[1]" den="[1 1]"/>
  <connect from="r.out"     to="e.in1"/>
  <connect from="plant.out" to="e.in2"/>
  <connect from="e.out"     to="k.in"/>
  <connect from="k.out"     to="c.in"/>
  <connect from="c.out"     to="plant.in"/>
  <log signal="plant.out" name="y"/>
</diagram>
