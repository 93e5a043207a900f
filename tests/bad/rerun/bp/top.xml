<?xml version="1.0"?>
<!-- includes bp_sub.xml, found only through BLOCKSIM_PATH (rerun/blocksim_path.case) -->
<diagram name="top" t_end="1" solver="rk4" step="0.5" output_step="0.5">
  <block id="src" type="Constant" value="1"/>
  <subsystem id="s" file="bp_sub.xml"/>
  <connect from="src.out" to="s.u"/>
  <log signal="s.y" name="y"/>
</diagram>
