<?xml version="1.0"?>
<!-- the experiment of facts_depth_1e300.json: a constant, logged -->
<diagram name="facts_depth_1e300" t_end="1" solver="rk4" step="0.5" output_step="0.5">
  <block id="src" type="Constant" value="1"/>
  <log signal="src.out" name="y"/>
</diagram>
