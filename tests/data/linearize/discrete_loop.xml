<!-- A discrete loop (sample time 0.1 s): r -> e = r - d -> G(z) = (0.5 z + 0.2)/(z^2 - 0.6 z + 0.1)
     -> y, fed back through a UnitDelay d. Closed loop:
     T(z) = (0.5 z^2 + 0.2 z) / (z^3 - 0.6 z^2 + 0.6 z + 0.2).
     tests/engine/linearize_linear_test.cpp. -->
<diagram name="discrete_loop" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="r"   type="Constant" value="0"/>
  <block id="e"   type="Sum" signs="+-"/>
  <block id="dtf" type="DiscreteTransferFcn" num="[0.5 0.2]" den="[1 -0.6 0.1]" period="0.1"/>
  <block id="d"   type="UnitDelay" x0="0" period="0.1"/>
  <connect from="r.out"   to="e.in1"/>
  <connect from="d.out"   to="e.in2"/>
  <connect from="e.out"   to="dtf.in"/>
  <connect from="dtf.out" to="d.in"/>
  <log signal="dtf.out" name="y"/>
</diagram>
