<diagram>
  <param name="k" value="1"/>
  <inport name="u"/>
  <block id="g" type="TestGain" k="k"/>
  <connect from="u" to="g.in"/>
  <outport name="y" from="g.out"/>
</diagram>
