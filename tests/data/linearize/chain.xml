<!-- A chain of Gain, TransferFcn, StateSpace and Sum with a direct path:
     y = (0.5 + 2/(s+3)) * (s+4)/(s^2+2s+5) * 2 u + 0.3 u.
     tests/engine/linearize_linear_test.cpp: its A, B, C, D, poles, zeros, DC gain and
     frequency response against the hand-written model and scipy.signal. -->
<diagram name="chain" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="u"  type="Constant" value="0"/>
  <block id="g"  type="Gain" k="2"/>
  <block id="tf" type="TransferFcn" num="[1 4]" den="[1 2 5]"/>
  <block id="ss" type="StateSpace" A="[-3]" B="[1]" C="[2]" D="[0.5]"/>
  <block id="g2" type="Gain" k="0.3"/>
  <block id="y"  type="Sum" signs="++"/>
  <connect from="u.out"  to="g.in"/>
  <connect from="g.out"  to="tf.in"/>
  <connect from="tf.out" to="ss.in"/>
  <connect from="ss.out" to="y.in1"/>
  <connect from="u.out"  to="g2.in"/>
  <connect from="g2.out" to="y.in2"/>
  <log signal="y.out" name="y"/>
</diagram>
