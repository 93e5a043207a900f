<?xml version="1.0"?>
<!-- Animations to pick with blocksim animate --from: two of kind cobot, one of kind arm. Not
     run itself ('wide' and 'arm' read columns it does not log): cobot.csv beside it stands for
     its run. -->
<diagram name="declared" t_end="1" solver="rk4" step="0.01" output_step="0.1">
  <block id="zero" type="Constant" value="0"/>
  <block id="size" type="Constant" value="0.2"/>
  <log signal="zero.out" name="s"/>
  <log signal="zero.out" name="X"/>
  <log signal="zero.out" name="Y"/>
  <log signal="zero.out" name="theta"/>
  <log signal="size.out" name="l1"/>
  <log signal="size.out" name="l2"/>
  <log signal="size.out" name="l3"/>
  <log signal="zero.out" name="phi1"/>
  <log signal="zero.out" name="phi2"/>
  <log signal="zero.out" name="phi3"/>
  <animation id="robot" kind="cobot" fps="10" size="160x90"/>
  <animation id="wide" kind="cobot" fps="10" size="160x90" l="l_hat"/>
  <animation id="arm" kind="arm"/>
</diagram>
