<diagram name="d" t_end="0.01" solver="rk4" step="0.001">
  <block id="pose" type="Constant" value="[0.464 0 0]"/>
  <block id="est" type="ArcLengthEstimator" path="user"
         R="s &lt; 0.5 ? 0.464 : 0.464 + (s - 0.5), s &lt; 0.5 ? s : 0.5, 0"/>
  <connect from="pose.out" to="est.R_c"/>
</diagram>
