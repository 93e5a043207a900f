<?xml version="1.0"?>
<!-- Two blocks exactly at their joints at t = 0: a Saturation whose input c = 1 is its upper
     limit, and a Switch whose control in2 = 0 is its threshold (it passes in1, the saturated
     signal, else in3 = -that). The switch's output drives an integrator y: y' = sw.
     tests/bad/linearize/at_saturation_limit.case, tests/cli/discrete_analysis_cli_test.cpp. -->
<diagram name="at_limits" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="c"   type="Constant" value="1"/>
  <block id="sat" type="Saturation" lower="-1" upper="1"/>
  <block id="ctl" type="Constant" value="0"/>
  <block id="neg" type="Gain" k="-1"/>
  <block id="sw"  type="Switch" threshold="0"/>
  <block id="y"   type="Integrator" x0="0"/>
  <connect from="c.out"   to="sat.in"/>
  <connect from="sat.out" to="neg.in"/>
  <connect from="sat.out" to="sw.in1"/>
  <connect from="ctl.out" to="sw.in2"/>
  <connect from="neg.out" to="sw.in3"/>
  <connect from="sw.out"  to="y.in"/>
  <log signal="y.out" name="y"/>
</diagram>
