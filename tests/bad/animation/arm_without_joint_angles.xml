<?xml version="1.0"?>
<!-- A two-link arm whose run logs only the flange position, not the joint angles. -->
<diagram name="arm" t_end="1" solver="rk4" step="0.01" output_step="0.1">
  <block id="q" type="Constant" value="[0.1 -0.2]"/>
  <block id="fk" type="DhChain" dh="[0.5 0 0 0 1; 0.4 0 0 0 1]"/>
  <connect from="q.out" to="fk.q"/>
  <log signal="fk.p" name="p"/>
  <animation id="arm" kind="arm"/>
</diagram>
