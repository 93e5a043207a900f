<?xml version="1.0"?>
<!-- A discrete unity negative-feedback loop (sample time h = 0.1 s) around the forward-Euler
     integrator L(z) = K h / (z - 1): its phase reaches -180 deg at the Nyquist frequency pi/h
     only. The closed loop's pole is z = 1 - K h (stable for 0 < K h < 2).
     tests/cli/discrete_analysis_cli_test.cpp derives its margins. -->
<diagram name="dint" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <param name="K" value="2"/>
  <block id="r" type="Constant" value="0"/>
  <block id="e" type="Sum" signs="+-"/>
  <block id="g" type="DiscreteTransferFcn" num="[K*0.1]" den="[1 -1]" period="0.1"/>
  <connect from="r.out" to="e.in1"/>
  <connect from="g.out" to="e.in2"/>
  <connect from="e.out" to="g.in"/>
  <log signal="g.out" name="y"/>
</diagram>
