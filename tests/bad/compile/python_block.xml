<?xml version="1.0"?>
<diagram name="python_block" t_end="1" solver="rk4" step="0.01">
  <block id="clk" type="Clock"/>
  <block id="fr" type="python" class="friction:Coulomb" Fc="2"/>
  <connect from="clk.out" to="fr.v"/>
  <log signal="fr.f" name="f"/>
</diagram>
