<?xml version="1.0"?>
<!-- Every way a connection's source address can be wrong (Compiler::resolve_source). -->
<diagram name="sources" t_end="1">
  <block id="c" type="Constant" value="1"/>
  <block id="g1" type="Gain" k="2"/>
  <block id="g2" type="Gain" k="2"/>
  <block id="g3" type="Gain" k="2"/>
  <block id="g4" type="Gain" k="2"/>
  <block id="g5" type="Gain" k="2"/>
  <block id="g6" type="Gain" k="2"/>
  <block id="g7" type="Gain" k="2"/>
  <block id="g8" type="Gain" k="2"/>
  <block id="g9" type="Gain" k="2"/>
  <block id="g10" type="Gain" k="2"/>
  <block id="g11" type="Gain" k="2"/>
  <block id="g12" type="Gain" k="2"/>
  <subsystem id="sub">
    <inport name="u"/>
    <block id="k" type="Gain" k="3"/>
    <connect from="u" to="k.in"/>
    <outport name="y" from="k.out"/>
  </subsystem>
  <connect from="c.out" to="g1.in"/>
  <connect from="c.out" to="sub.u"/>
  <connect from="g1..out" to="g2.in"/>
  <connect from=".out" to="g3.in"/>
  <connect from="g1." to="g4.in"/>
  <connect from="nothing" to="g5.in"/>
  <connect from="g1.out.x" to="g6.in"/>
  <connect from="g1.outt" to="g7.in"/>
  <connect from="g1.in" to="g8.in"/>
  <connect from="gg1.out" to="g9.in"/>
  <connect from="sub.z" to="g10.in"/>
  <connect from="sub.y.q" to="g11.in"/>
  <connect from="sub.k.out" to="g12.in"/>
</diagram>
