<?xml version="1.0"?>
<diagram name="duplicate_type" t_end="1" solver="rk4" step="0.1" output_step="0.1">
  <plugin file="libblocksim_test_throwing.so"/>
  <plugin file="libblocksim_test_twin.so"/>
  <block id="c" type="Constant" value="1"/>

  <log signal="c.out" name="c"/>
</diagram>
