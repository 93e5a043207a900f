<diagram name="unknown_log_signal" t_end="1" solver="rk4" step="0.1" output_step="0.1">
  <block id="src" type="Constant" value="1"/>
  <log signal="src.outt" name="y"/>
</diagram>
