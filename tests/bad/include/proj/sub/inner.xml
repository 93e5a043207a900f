<diagram>
  <inport name="u"/>
  <block id="g" type="Gain" k="3"/>
  <connect from="u" to="g.in"/>
  <outport name="y" from="g.out"/>
</diagram>
