<?xml version="1.0"?>
<diagram name="shadows_builtin" t_end="1" solver="rk4" step="0.1" output_step="0.1">
  <plugin file="libblocksim_test_shadow.so"/>
  <block id="c" type="Constant" value="1"/>

  <log signal="c.out" name="c"/>
</diagram>
