<diagram name="two_drivers" t_end="1" solver="rk4" step="0.1" output_step="0.1">
  <block id="a" type="Constant" value="1"/>
  <block id="b" type="Constant" value="2"/>
  <block id="g" type="Gain" k="2"/>
  <connect from="a.out" to="g.in"/>
  <connect from="b.out" to="g.in"/>
  <log signal="g.out" name="y"/>
</diagram>
