<?xml version="1.0"?>
<!-- A discrete unity negative-feedback loop (sample time h = 0.1 s) around
     L(z) = K h / (z (z - 1)): a delayed forward-Euler integrator. Opening the loop at e.out
     gives L; the closed loop's poles are the roots of z^2 - z + K h (stable for K h < 1).
     tests/cli/discrete_analysis_cli_test.cpp derives its margins. -->
<diagram name="dloop" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <param name="K" value="2"/>
  <block id="r" type="Constant" value="0"/>
  <block id="e" type="Sum" signs="+-"/>
  <block id="g" type="DiscreteTransferFcn" num="[K*0.1]" den="[1 -1 0]" period="0.1"/>
  <connect from="r.out" to="e.in1"/>
  <connect from="g.out" to="e.in2"/>
  <connect from="e.out" to="g.in"/>
  <log signal="g.out" name="y"/>
</diagram>
