<diagram t_end="1" solver="rk4" step="0.5" output_step="0.5">
  <subsystem id="me" file="self_include.xml"/>
</diagram>
