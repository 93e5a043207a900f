<?xml version="1.0"?>
<!-- A continuous plant P(s) = 1/(s + 1) under a sampled PI controller (sample time
     h = 0.1 s): the plant's output sampled by a zero-order hold y_s, e = r - y_s,
     C(z) = (0.8 z - 0.6)/(z - 1), its output held into the plant. At the sample instants the
     plant is P_d(z) = (1 - a)/(z - a), a = exp(-h) (its zero-order-hold discretisation), and
     r -> y is T(z) = C P_d / (1 + C P_d)
                    = (1 - a)(0.8 z - 0.6) / ((z - 1)(z - a) + (1 - a)(0.8 z - 0.6)).
     tests/cli/discrete_analysis_cli_test.cpp. -->
<diagram name="sampled_pi" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="r"     type="Constant" value="0"/>
  <block id="ys"    type="ZeroOrderHold" period="0.1"/>
  <block id="e"     type="Sum" signs="+-"/>
  <block id="c"     type="DiscreteTransferFcn" num="[0.8 -0.6]" den="[1 -1]" period="0.1"/>
  <block id="plant" type="TransferFcn" num="[1]" den="[1 1]"/>
  <connect from="plant.out" to="ys.in"/>
  <connect from="r.out"     to="e.in1"/>
  <connect from="ys.out"    to="e.in2"/>
  <connect from="e.out"     to="c.in"/>
  <connect from="c.out"     to="plant.in"/>
  <log signal="plant.out" name="y"/>
</diagram>
