<diagram name="check_settings_incomplete" >
  <block id="x" type="Integrator" x0="1"/>
  <block id="g" type="Gain" k="-1"/>
  <connect from="x.out" to="g.in"/>
  <connect from="g.out" to="x.in"/>
  <log signal="x.out" name="x"/>
</diagram>
