<diagram name="unknown_port" t_end="1" solver="rk4" step="0.1" output_step="0.1">
  <block id="src" type="Constant" value="1"/>
  <block id="g" type="Gain" k="2"/>
  <connect from="src.out" to="g.inn"/>
  <log signal="g.out" name="y"/>
</diagram>
