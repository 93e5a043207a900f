<diagram name="d" t_end="1" solver="rk4" step="0.01">
  <block id="f" type="Fcn" inputs="2" expr="u1*u2" derivative="1" wrt="s"/>
  <block id="c" type="Constant" value="1"/>
  <connect from="c.out" to="f.in1"/>
  <connect from="c.out" to="f.in2"/>
</diagram>
