<diagram t_end="1" solver="rk4" step="0.5" output_step="0.5">
  <param name="col" value="force" type="string"/>
  <param name="blk" value="c" type="string"/>
  <block id="c" type="Constant" value="1"/>
  <log signal="${blk}.out" name="${col}_n"/>
</diagram>
