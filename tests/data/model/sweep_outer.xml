<!-- Included by sweep_top.xml: its params k, signs, c and an inline subsystem `inner`. -->
<diagram name="sweep_outer">
  <param name="k" value="1"/>
  <param name="signs" type="string" value="++"/>
  <param name="c" value="[0.5 0.25]"/>
  <inport name="u"/>
  <subsystem id="inner">
    <param name="m" value="k*2"/>
    <inport name="u"/>
    <block id="g" type="Gain" k="m"/>
    <block id="off" type="Constant" value="c"/>
    <block id="sum" type="Sum" signs="${signs}"/>
    <connect from="u" to="g.in"/>
    <connect from="g.out" to="sum.in1"/>
    <connect from="off.out" to="sum.in2"/>
    <outport name="y" from="sum.out"/>
  </subsystem>
  <connect from="u" to="inner.u"/>
  <outport name="y" from="inner.y"/>
</diagram>
