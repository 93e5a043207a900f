<?xml version="1.0"?>
<!-- the other diagram the record's argv runs (rerun/argv_other_file.case) -->
<diagram name="b" t_end="1" solver="rk4" step="0.5" output_step="0.5">
  <block id="src" type="Constant" value="2"/>
  <log signal="src.out" name="y"/>
</diagram>
