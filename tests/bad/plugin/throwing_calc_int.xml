<?xml version="1.0"?>
<diagram name="throwing_calc_int" t_end="1" solver="rk4" step="0.1" output_step="0.1">
  <plugin file="libblocksim_test_throwing.so"/>
  <block id="c" type="Constant" value="1"/>
  <block id="t" type="TestThrower" throw_in="calc_int" at="0.5"/>
  <connect from="c.out" to="t.in"/>
  <log signal="t.out" name="x"/>
  <log signal="c.out" name="c"/>
</diagram>
