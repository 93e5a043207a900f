<diagram name="nested_top" t_end="2*T" solver="rk4" step="0.01">
  <param name="T" value="5"/>
  <param name="gain" value="3"/>
  <block id="src" type="TestSource" value="[1 2]"/>
  <subsystem id="a" file="nested/level1.xml" k="gain"/>
  <connect from="src.out" to="a.u"/>
  <log signal="a.y" name="y"/>
</diagram>
