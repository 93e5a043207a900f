<diagram t_end="1" solver="rk4" step="0.5" output_step="0.5">
  <block id="c" type="Constant" value="1"/>
  <subsystem id="s" file="scaled.xml"/>
  <connect from="c.out" to="s.u"/>
  <log signal="s.y" name="y"/>
</diagram>
