<diagram>
  <param name="gain_k" value="3"/>
  <inport name="u"/>
  <block id="g" type="Gain" k="gain_k"/>
  <connect from="u" to="g.in"/>
  <outport name="y" from="g.out"/>
</diagram>
