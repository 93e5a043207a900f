<?xml version="1.0"?>
<!-- A matrix signal: K u with a 2x3 gain, and a 2x2 constant logged as name[r][c]. -->
<diagram name="matrix" t_end="1" solver="rk4" step="0.1" output_step="0.5">
  <block id="u" type="Constant" value="[1 2 3]"/>
  <block id="K" type="Gain" k="[1 0 1; 0 2 0]"/>
  <block id="M" type="Constant" value="[1 2; 3 4]"/>
  <connect from="u.out" to="K.in"/>
  <log signal="K.out" name="y"/>
  <log signal="M.out" name="M"/>
</diagram>
