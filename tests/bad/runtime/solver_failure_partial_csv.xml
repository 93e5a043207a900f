<diagram name="solver_failure_partial_csv" t_end="2" output_step="0.01" solver="cvode-bdf" rtol="1e-6" atol="1e-8">
  <block id="x" type="Integrator" x0="1"/>
  <block id="sq" type="Product" ops="**"/>
  <connect from="x.out" to="sq.in1"/>
  <connect from="x.out" to="sq.in2"/>
  <connect from="sq.out" to="x.in"/>
  <log signal="x.out" name="x"/>
</diagram>
