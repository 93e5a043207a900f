<diagram name="d" t_end="1" solver="rk4" step="0.01">
  <block id="arc" type="ArcLengthSource"/>
  <block id="E" type="UserResize" E="0.2 + 0.01*s"/>
  <connect from="arc.s" to="E.s"/>
</diagram>
