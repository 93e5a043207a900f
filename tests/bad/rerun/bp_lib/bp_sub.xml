<?xml version="1.0"?>
<!-- a library subsystem in a BLOCKSIM_PATH directory (rerun/blocksim_path.case) -->
<diagram>
  <inport name="u"/>
  <block id="g" type="Gain" k="3"/>
  <connect from="u" to="g.in"/>
  <outport name="y" from="g.out"/>
</diagram>
