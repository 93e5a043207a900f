<?xml version="1.0"?>
<!-- the diagram a hand-made record names, with its sha256 (rerun/argv_other_file.case) -->
<diagram name="a" t_end="1" solver="rk4" step="0.5" output_step="0.5">
  <block id="src" type="Constant" value="1"/>
  <log signal="src.out" name="y"/>
</diagram>
