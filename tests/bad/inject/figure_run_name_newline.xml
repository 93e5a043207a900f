<?xml version="1.0"?>
<diagram name="figure_run_name_newline" t_end="1" solver="rk4" step="0.5" output_step="0.5">
  <block id="src" type="Constant" value="1"/>
  <log signal="src.out" name="y"/>
  <figure id="f" number="1" caption="y">
    <series x="t" y="y"/>
  </figure>
</diagram>
