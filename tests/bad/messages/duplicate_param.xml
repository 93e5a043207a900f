<diagram t_end="1" solver="rk4" step="0.5" output_step="0.5">
  <param name="a" value="1"/>
  <param name="a" value="2"/>
</diagram>
