<?xml version="1.0"?>
<!-- Van der Pol with one figure whose caption names its parameter: per-run figure folders. -->
<diagram name="vdp_figure" t_end="2" solver="rk4" step="0.01" output_step="0.05">
  <param name="mu" value="1"/>
  <block id="x1" type="Integrator" x0="2"/>
  <block id="x2" type="Integrator" x0="0"/>
  <block id="f"  type="Fcn" inputs="2" expr="mu*(1-u1^2)*u2-u1"/>
  <connect from="x2.out" to="x1.in"/>
  <connect from="x1.out" to="f.in1"/>
  <connect from="x2.out" to="f.in2"/>
  <connect from="f.out"  to="x2.in"/>
  <log signal="x1.out" name="x"/>
  <log signal="x2.out" name="v"/>
  <figure id="fig_vdp" caption="Van der Pol, mu = ${mu}" xlabel="t [s]" ylabel="x">
    <series x="t" y="x" title="x"/>
  </figure>
</diagram>
