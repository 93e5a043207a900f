<?xml version="1.0"?>
<!-- A discrete loop: xd(k+1) = a xd(k) + c + u, fixed point xd = (c + u) / (1 - a). -->
<diagram name="discrete" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <param name="a" value="0.5"/>
  <block id="c"   type="Constant" value="1"/>
  <block id="u"   type="Constant" value="0"/>
  <block id="next" type="Fcn" inputs="3" expr="a*u1 + u2 + u3"/>
  <block id="d"   type="UnitDelay" period="0.1" x0="0"/>
  <connect from="d.out"    to="next.in1"/>
  <connect from="c.out"    to="next.in2"/>
  <connect from="u.out"    to="next.in3"/>
  <connect from="next.out" to="d.in"/>
  <log signal="d.out" name="d"/>
</diagram>
