<?xml version="1.0"?>
<!-- A DC motor (DcMotorSpeed) driven by a constant voltage, and the friction (SmoothFriction)
     at its shaft speed: both blocks come from the plugin of this folder, loaded with
       blocksim run motor_friction.xml --plugin build-plugin/libroboblocks.so
     Closed form: w(t) = K U + (w0 - K U) exp(-t / tau), F = Fc tanh(w / v_s) + b w. -->
<diagram name="motor_friction" title="DC motor speed and joint friction" t_end="0.5"
         solver="cvode-bdf" rtol="1e-10" atol="1e-12" output_step="0.01">
  <param name="U" value="12"/>  <!-- armature voltage [V] -->
  <block id="u" type="Constant" value="U"/>
  <block id="motor" type="DcMotorSpeed" K="2" tau="0.05" w0="1"/>
  <block id="friction" type="SmoothFriction" Fc="0.5" b="0.02" v_s="5"/>
  <connect from="u.out" to="motor.u"/>
  <connect from="motor.w" to="friction.v"/>
  <log signal="motor.w" name="w"/>
  <log signal="friction.F" name="F"/>
</diagram>
