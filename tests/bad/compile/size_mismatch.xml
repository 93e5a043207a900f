<diagram name="size_mismatch" t_end="1" solver="rk4" step="0.1" output_step="0.1">
  <block id="src" type="Constant" value="[1 2 3]"/>
  <block id="x" type="Integrator" x0="[0 0]"/>
  <connect from="src.out" to="x.in"/>
  <log signal="x.out" name="x"/>
</diagram>
