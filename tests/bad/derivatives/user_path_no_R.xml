<diagram name="d" t_end="1" solver="rk4" step="0.01">
  <block id="arc" type="ArcLengthSource"/>
  <block id="ref" type="WorkspaceReference" path="user" kN="0, 0, 0"/>
  <connect from="arc.s" to="ref.s"/>
</diagram>
