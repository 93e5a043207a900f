<?xml version="1.0"?>
<!-- another bp_sub.xml, in the include directory a hand-made record lists (rerun/include_found_elsewhere.case) -->
<diagram>
  <inport name="u"/>
  <block id="g" type="Gain" k="5"/>
  <connect from="u" to="g.in"/>
  <outport name="y" from="g.out"/>
</diagram>
