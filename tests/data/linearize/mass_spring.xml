<?xml version="1.0"?>
<!-- A mass on a spring with damping, driven by a force f: x'' = (f - c x' - k x) / m. -->
<diagram name="mass_spring" t_end="5" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <param name="k" value="4"/>
  <block id="f"   type="Constant" value="0"/>
  <block id="acc" type="Fcn" inputs="3" expr="(u1 - 0.5*u2 - k*u3) / 2"/>
  <block id="v"   type="Integrator" x0="0"/>
  <block id="x"   type="Integrator" x0="1"/>
  <connect from="f.out"   to="acc.in1"/>
  <connect from="v.out"   to="acc.in2"/>
  <connect from="x.out"   to="acc.in3"/>
  <connect from="acc.out" to="v.in"/>
  <connect from="v.out"   to="x.in"/>
  <log signal="x.out" name="x"/>
</diagram>
