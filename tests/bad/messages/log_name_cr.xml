<diagram t_end="1" solver="rk4" step="0.5" output_step="0.5">
  <block id="c" type="Constant" value="1"/>
  <log signal="c.out" name="x&#13;y"/>
</diagram>
