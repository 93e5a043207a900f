<diagram name="unconnected_input" t_end="1" solver="rk4" step="0.1" output_step="0.1">
  <block id="src" type="Constant" value="1"/>
  <block id="g" type="Gain" k="2"/>
  <log signal="g.out" name="y"/>
</diagram>
