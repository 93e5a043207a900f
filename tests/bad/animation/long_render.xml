<?xml version="1.0"?>
<!-- A fast run of 200 simulated seconds whose animation is long to render: 6001 frames at
     30 fps (for Ctrl-C during the render). -->
<diagram name="long_render" t_end="200" solver="rk4" step="1" output_step="1">
  <block id="zero" type="Constant" value="0"/>
  <block id="size" type="Constant" value="0.2"/>
  <block id="clock" type="Clock"/>
  <log signal="clock.out" name="X"/>
  <log signal="zero.out" name="Y"/>
  <log signal="zero.out" name="theta"/>
  <log signal="size.out" name="l1"/>
  <log signal="size.out" name="l2"/>
  <log signal="size.out" name="l3"/>
  <log signal="zero.out" name="phi1"/>
  <log signal="zero.out" name="phi2"/>
  <log signal="zero.out" name="phi3"/>
  <animation id="robot" kind="cobot" size="640x360"/>
</diagram>
