<diagram name="no_part_left_on_refusal" t_end="1e12" output_step="1e-3" solver="cvode-bdf" rtol="1e-6" atol="1e-8">
  <block id="x" type="Integrator" x0="1"/>
  <block id="g" type="Gain" k="-1"/>
  <connect from="x.out" to="g.in"/>
  <connect from="g.out" to="x.in"/>
  <log signal="x.out" name="x"/>
</diagram>
