<diagram name="level2">
  <param name="k" value="1"/>
  <inport name="u"/>

  <subsystem id="c" file="../level3.xml" k="k+1"/>
  <connect from="u" to="c.u"/>
  <outport name="y" from="c.y"/>
</diagram>
