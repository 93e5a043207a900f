<!-- Level 1 of 3. Its root settings are ignored when it is included. -->
<diagram t_end="99" solver="euler">
  <param name="k" value="1"/>
  <inport name="u"/>
  <subsystem id="b" file="deeper/level2.xml" k="2*k"/>
  <connect from="u" to="b.u"/>
  <outport name="y" from="b.y"/>
</diagram>
