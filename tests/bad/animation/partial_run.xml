<?xml version="1.0"?>
<!-- A run that fails part-way (x' = x^2 escapes at t = 1) and declares an animation: its rows
     up to t = 0.9 are kept, and so is their animation. -->
<diagram name="partial_run" t_end="2" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="x" type="Integrator" x0="1"/>
  <block id="sq" type="Fcn" inputs="1" expr="u^2"/>
  <connect from="x.out" to="sq.in"/>
  <connect from="sq.out" to="x.in"/>
  <block id="zero" type="Constant" value="0"/>
  <block id="size" type="Constant" value="0.2"/>
  <log signal="x.out" name="X"/>
  <log signal="zero.out" name="Y"/>
  <log signal="zero.out" name="theta"/>
  <log signal="size.out" name="l1"/>
  <log signal="size.out" name="l2"/>
  <log signal="size.out" name="l3"/>
  <log signal="zero.out" name="phi1"/>
  <log signal="zero.out" name="phi2"/>
  <log signal="zero.out" name="phi3"/>
  <animation id="robot" kind="cobot" fps="10" size="160x90"/>
</diagram>
