<?xml version="1.0"?>
<!-- Fig. 5.17: reference generator for the resize forced by the swash-plate mechanism (SPEC
     4.7). The disc angle beta(s) = c_amp sin(c_freq s) + c_off (5.70) = S-59, with c_amp and
     c_off in rad and c_freq in rad/m (reading A of erratum ER-11), drives the slider-crank
     l(beta) of (3.5) = S-5; its s-derivatives follow by the chain rule (S-6..S-8). All modules
     move together: l_1 = l_2 = l_3 = l, alpha_i constant. -->
<diagram figure="5.17" title="Reference generator for forced resize">
  <param name="c_amp" value="0.1"/>    <!-- [rad] -->
  <param name="c_freq" value="3"/>     <!-- [rad/m] -->
  <param name="c_off" value="0.2"/>    <!-- [rad] -->
  <param name="d_r" value="0.1475"/>   <!-- connecting-rod length [m] -->
  <param name="d_c" value="0.125"/>    <!-- crank (disc) radius [m] -->
  <param name="alpha1" value="-pi/6"/>
  <param name="alpha2" value="pi/2"/>
  <param name="alpha3" value="7*pi/6"/>
  <inport name="s"/>
  <block id="disc" type="DiscAngle" c_amp="c_amp" c_freq="c_freq" c_off="c_off"/>
  <block id="mech" type="SwashPlate" d_r="d_r" d_c="d_c"/>
  <block id="E_1" type="ResizeAssemble" alpha="alpha1"/>
  <block id="E_2" type="ResizeAssemble" alpha="alpha2"/>
  <block id="E_3" type="ResizeAssemble" alpha="alpha3"/>
  <connect from="s" to="disc.s"/>
  <connect from="disc.beta" to="mech.beta"/>
  <connect from="disc.dbeta" to="mech.dbeta"/>
  <connect from="disc.ddbeta" to="mech.ddbeta"/>
  <connect from="mech.l" to="E_1.l"/> <connect from="mech.dl" to="E_1.dl"/> <connect from="mech.ddl" to="E_1.ddl"/>
  <connect from="mech.l" to="E_2.l"/> <connect from="mech.dl" to="E_2.dl"/> <connect from="mech.ddl" to="E_2.ddl"/>
  <connect from="mech.l" to="E_3.l"/> <connect from="mech.dl" to="E_3.dl"/> <connect from="mech.ddl" to="E_3.ddl"/>
  <outport name="E1" from="E_1.E"/> <outport name="dE1" from="E_1.dE"/> <outport name="ddE1" from="E_1.ddE"/>
  <outport name="E2" from="E_2.E"/> <outport name="dE2" from="E_2.dE"/> <outport name="ddE2" from="E_2.ddE"/>
  <outport name="E3" from="E_3.E"/> <outport name="dE3" from="E_3.dE"/> <outport name="ddE3" from="E_3.ddE"/>
  <outport name="beta" from="disc.beta"/>
  <outport name="dbeta" from="disc.dbeta"/>
  <outport name="ddbeta" from="disc.ddbeta"/>
  <outport name="l" from="mech.l"/>
  <outport name="dl" from="mech.dl"/>
  <outport name="ddl" from="mech.ddl"/>
</diagram>
