<?xml version="1.0"?>
<!-- A unit delay: a discrete state. -->
<diagram name="discrete" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="c" type="Constant" value="1"/>
  <block id="d" type="UnitDelay" period="0.1" x0="0"/>
  <connect from="c.out" to="d.in"/>
</diagram>
