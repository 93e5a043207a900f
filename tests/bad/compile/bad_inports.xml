<?xml version="1.0"?>
<!-- Subsystem inports that resolve to no source (Compiler::resolve_source). -->
<diagram name="inports" t_end="1">
  <block id="c" type="Constant" value="1"/>
  <subsystem id="p">
    <inport name="u"/>
    <outport name="y" from="u"/>
  </subsystem>
  <subsystem id="q">
    <inport name="u"/>
    <block id="k" type="Gain" k="3"/>
    <connect from="u" to="k.in"/>
    <outport name="y" from="k.out"/>
  </subsystem>
  <subsystem id="r">
    <inport name="u"/>
    <subsystem id="inner">
      <inport name="v"/>
      <block id="m" type="Gain" k="3"/>
      <connect from="v" to="m.in"/>
      <outport name="w" from="m.out"/>
    </subsystem>
    <connect from="u" to="inner.v"/>
    <outport name="y" from="inner.w"/>
  </subsystem>
  <block id="g" type="Gain" k="2"/>
  <block id="h" type="Gain" k="2"/>
  <connect from="p.y" to="p.u"/>
  <connect from="q.y" to="g.in"/>
  <connect from="c.out" to="r.u"/>
  <connect from="r.inner.w" to="h.in"/>
</diagram>
