<!-- blocksim::Model::set (tests/package/model_reinit_test.cpp): every kind of parameter, two
     levels of subsystems (a file subsystem with an inline one inside), a size change and
     params that reach a run setting and a <log> name. -->
<diagram name="sweep_top" t_end="T" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.05">
  <param name="a" value="2"/>
  <param name="b" value="a*3"/>
  <param name="v" value="[1 2]"/>
  <param name="sg" type="string" value="+-"/>
  <param name="unused" value="7"/>
  <param name="w0" value="[1 2]"/>
  <param name="T" value="1"/>
  <param name="lname" type="string" value="x"/>
  <block id="src" type="Constant" value="v"/>
  <subsystem id="outer" file="sweep_outer.xml" k="b+1" signs="${sg}"/>
  <block id="x" type="Integrator" x0="[0 0]"/>
  <block id="w" type="Constant" value="w0"/>
  <connect from="src.out" to="outer.u"/>
  <connect from="outer.y" to="x.in"/>
  <log signal="x.out" name="${lname}"/>
  <log signal="w.out" name="w"/>
</diagram>
