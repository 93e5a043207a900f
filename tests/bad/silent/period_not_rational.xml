<diagram name="period_not_rational" t_end="1" output_step="0.1" solver="rk4" step="0.1">
  <block id="c" type="Constant" value="1"/>
  <block id="a" type="UnitDelay" period="1e-12"/>
  <connect from="c.out" to="a.in"/>
  <log signal="a.out" name="a"/>
</diagram>
