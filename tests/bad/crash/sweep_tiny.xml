<?xml version="1.0"?>
<!-- a diagram to sweep: a Constant through a Gain k -->
<diagram name="sweep_tiny" t_end="1" solver="rk4" step="0.5" output_step="0.5">
  <param name="k" value="2"/>
  <block id="src" type="Constant" value="1"/>
  <block id="g" type="Gain" k="k"/>
  <connect from="src.out" to="g.in"/>
  <log signal="g.out" name="y"/>
</diagram>
