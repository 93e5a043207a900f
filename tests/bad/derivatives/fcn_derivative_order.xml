<diagram name="d" t_end="1" solver="rk4" step="0.01">
  <block id="f" type="Fcn" expr="u^2" derivative="4"/>
  <block id="c" type="Constant" value="1"/>
  <connect from="c.out" to="f.in"/>
</diagram>
