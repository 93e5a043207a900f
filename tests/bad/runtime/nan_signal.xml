<?xml version="1.0"?>
<!-- x' = sqrt(1 - t): the argument turns negative after t = 1, so the derivative becomes NaN
     mid-run; the engine must stop, name the block, keep the rows before it and exit 3. -->
<diagram name="nan_signal" t_end="2" solver="rk4" step="0.01" output_step="0.1">
  <block id="clock" type="Clock"/>
  <block id="f" type="Fcn" inputs="1" expr="sqrt(1-u)"/>
  <block id="x" type="Integrator" x0="0"/>
  <connect from="clock.out" to="f.in"/>
  <connect from="f.out" to="x.in"/>
  <log signal="x.out" name="x"/>
</diagram>
