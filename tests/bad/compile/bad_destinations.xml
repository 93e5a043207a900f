<?xml version="1.0"?>
<!-- Every way a connection's destination can be wrong (Compiler::connect_all). -->
<diagram name="destinations" t_end="1">
  <block id="c" type="Constant" value="1"/>
  <block id="g1" type="Gain" k="2"/>
  <block id="g2" type="Gain" k="2"/>
  <block id="g3" type="Gain" k="2"/>
  <subsystem id="sub">
    <inport name="u"/>
    <block id="k" type="Gain" k="3"/>
    <connect from="u" to="k.in"/>
    <outport name="y" from="k.out"/>
  </subsystem>
  <connect from="c.out" to="g1.in"/>
  <connect from="g1.out" to="g2.in"/>
  <connect from="g2.out" to="g3.in"/>
  <connect from="c.out" to="g2..in"/>
  <connect from="c.out" to="sub.u.x"/>
  <connect from="c.out" to="zz.in"/>
  <connect from="c.out" to="g3.inn"/>
  <connect from="c.out" to="g3.out"/>
  <connect from="c.out" to="sub.v"/>
  <connect from="c.out" to="sub.u"/>
  <connect from="g1.out" to="sub.u"/>
  <connect from="c.out" to="g1.in"/>
  <connect from="c.out" to="g1"/>
</diagram>
