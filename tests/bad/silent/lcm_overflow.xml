<diagram name="lcm_overflow" t_end="1e-6" output_step="1e-7" solver="rk4" step="1e-7">
  <block id="c" type="Constant" value="1"/>
  <block id="a" type="UnitDelay" period="1/999999937"/>
  <block id="b" type="UnitDelay" period="1/999999929"/>
  <connect from="c.out" to="a.in"/>
  <connect from="c.out" to="b.in"/>
  <log signal="a.out" name="a"/>
</diagram>
