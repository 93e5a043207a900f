<!-- A user path whose kN has the wrong sign in Y: `blocksim check` must warn. -->
<diagram name="user_path" t_end="1" solver="rk4" step="0.001" output_step="0.01">
  <param name="k" value="sqrt(0.464^2 + 1)"/>
  <block id="arc" type="ArcLengthSource"/>
  <block id="ref" type="WorkspaceReference" path="user"
         R="0.464*cos(s/k), 0.464*sin(s/k), s/k"
         T="-0.464/k*sin(s/k), 0.464/k*cos(s/k), 1/k"
         kN="-0.464/k^2*cos(s/k), 0.464/k^2*sin(s/k), 0" check_range="[0 3]"/>
  <connect from="arc.s" to="ref.s"/>
  <log signal="ref.R" name="R"/>
</diagram>
