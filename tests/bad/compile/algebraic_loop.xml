<diagram name="algebraic_loop" t_end="1" solver="rk4" step="0.1" output_step="0.1">
  <block id="f1" type="Fcn" inputs="1" expr="u+1"/>
  <block id="f2" type="Fcn" inputs="1" expr="2*u"/>
  <connect from="f1.out" to="f2.in"/>
  <connect from="f2.out" to="f1.in"/>
  <log signal="f1.out" name="y"/>
</diagram>
