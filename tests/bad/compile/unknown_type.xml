<diagram name="unknown_type" t_end="1" solver="rk4" step="0.1" output_step="0.1">
  <block id="src" type="Constnat" value="1"/>
</diagram>
