<?xml version="1.0"?>
<!-- a diagram name ending in '\' and block ids with '"', '\' and the record syntax { } | < > -->
<diagram name="name &quot;q&quot; \" t_end="1" solver="rk4" step="0.5" output_step="0.5">
  <block id="s&quot;];x[label=&quot;{x}|&lt;p&gt;\" type="Constant" value="1"/>
  <block id="g\" type="Gain" k="2"/>
  <connect from="s&quot;];x[label=&quot;{x}|&lt;p&gt;\.out" to="g\.in"/>
  <log signal="g\.out" name="y"/>
</diagram>
