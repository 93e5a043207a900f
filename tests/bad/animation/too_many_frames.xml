<?xml version="1.0"?>
<!-- A small cobot-like run: constants in place of the kinematics, logged under the names of the
     chapter 5 experiments. 2000 s at 30 fps is 60001 frames: refused before the run. -->
<diagram name="cobot" t_end="2000" solver="rk4" step="0.01" output_step="10">
  <block id="zero" type="Constant" value="0"/>
  <block id="size" type="Constant" value="0.2"/>
  <log signal="zero.out" name="s"/>
  <log signal="zero.out" name="X"/>
  <log signal="zero.out" name="Y"/>
  <log signal="zero.out" name="theta"/>
  <log signal="size.out" name="l1"/>
  <log signal="size.out" name="l2"/>
  <log signal="size.out" name="l3"/>
  <log signal="zero.out" name="phi1"/>
  <log signal="zero.out" name="phi2"/>
  <log signal="zero.out" name="phi3"/>
  <animation id="robot" kind="cobot" fps="30"/>
</diagram>
