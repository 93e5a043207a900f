<diagram t_end="1" solver="rk4" step="0.5" output_step="0.5">
  <param name="k" value="fast" type="string"/>
  <block id="c" type="Constant" value="1"/>
  <block id="g" type="Gain" k="2*k"/>
  <connect from="c.out" to="g.in"/>
</diagram>
