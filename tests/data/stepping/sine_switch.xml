<?xml version="1.0"?>
<!-- A diagram without continuous states: a Sine (1 rad/s) into the control input of a Switch
     between 1 and -1. y must be 1 where sin t >= 0 and -1 elsewhere, i.e. -1 at the rows
     3.5 .. 6.0, 9.5 and 10 (tests/engine/stepping_test.cpp runs it under every solver). -->
<diagram name="sine_switch" t_end="10" output_step="0.5" solver="cvode-bdf" rtol="1e-6"
         atol="1e-8" max_step="0.1">
  <block id="sine" type="Sine" amplitude="1" frequency="1"/>
  <block id="plus" type="Constant" value="1"/>
  <block id="minus" type="Constant" value="-1"/>
  <block id="sw" type="Switch" threshold="0"/>
  <connect from="plus.out" to="sw.in1"/>
  <connect from="sine.out" to="sw.in2"/>
  <connect from="minus.out" to="sw.in3"/>
  <log signal="sine.out" name="u"/>
  <log signal="sw.out" name="y"/>
</diagram>
