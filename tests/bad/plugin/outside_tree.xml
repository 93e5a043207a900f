<?xml version="1.0"?>
<diagram name="outside_tree" t_end="1" solver="rk4" step="0.1" output_step="0.1">
  <plugin file="/bin/sh"/>
  <block id="c" type="Constant" value="1"/>

  <log signal="c.out" name="c"/>
</diagram>
