<!-- A feedback loop: r -> e = r - sensor -> Gain 4 -> plant 1/(s^2 + s) -> y, with the sensor
     10/(s + 10) (a StateSpace) in the feedback path. Closed loop:
     T(s) = (4 s + 40) / (s^3 + 11 s^2 + 10 s + 40).
     tests/engine/linearize_linear_test.cpp. -->
<diagram name="feedback" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="r"      type="Constant" value="0"/>
  <block id="e"      type="Sum" signs="+-"/>
  <block id="k"      type="Gain" k="4"/>
  <block id="plant"  type="TransferFcn" num="[1]" den="[1 1 0]"/>
  <block id="sensor" type="StateSpace" A="[-10]" B="[10]" C="[1]" D="0"/>
  <connect from="r.out"      to="e.in1"/>
  <connect from="sensor.out" to="e.in2"/>
  <connect from="e.out"      to="k.in"/>
  <connect from="k.out"      to="plant.in"/>
  <connect from="plant.out"  to="sensor.in"/>
  <log signal="plant.out" name="y"/>
</diagram>
