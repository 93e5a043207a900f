<?xml version="1.0"?>
<!-- Fig. 5.3: resize-space reference generator, free resize. For each wheel i it gives
     E_i = [l_i, alpha_i], dE_i/ds and d2E_i/ds2 as analytic functions of s (SPEC 4.3). The shape
     of the expansion is SPEC proposal P-1 (the dissertation gives only where each expansion
     starts): l_i = l0 + dl_i b((s - s0_i)/w_i), b(x) = 64 x^3 (1-x)^3, alpha_i constant.
     dl_i = 0 keeps wheel i at l0. -->
<diagram figure="5.3" title="Resize-space reference generator (free resize)">
  <param name="l0" value="0.2"/>                       <!-- base size [m] -->
  <param name="alpha1" value="-pi/6"/>                 <!-- module angles [rad], SPEC 5.1 -->
  <param name="alpha2" value="pi/2"/>
  <param name="alpha3" value="7*pi/6"/>
  <param name="profile" type="string" value="bump"/>   <!-- bump (P-1) | smoothstep -->
  <param name="s0_1" value="0"/> <param name="w_1" value="1"/> <param name="dl_1" value="0"/>
  <param name="s0_2" value="0"/> <param name="w_2" value="1"/> <param name="dl_2" value="0"/>
  <param name="s0_3" value="0"/> <param name="w_3" value="1"/> <param name="dl_3" value="0"/>
  <inport name="s"/>
  <block id="E_1" type="FreeResize" l0="l0" alpha="alpha1" s0="s0_1" w="w_1" dl="dl_1"
         profile="${profile}"/>
  <block id="E_2" type="FreeResize" l0="l0" alpha="alpha2" s0="s0_2" w="w_2" dl="dl_2"
         profile="${profile}"/>
  <block id="E_3" type="FreeResize" l0="l0" alpha="alpha3" s0="s0_3" w="w_3" dl="dl_3"
         profile="${profile}"/>
  <connect from="s" to="E_1.s"/>
  <connect from="s" to="E_2.s"/>
  <connect from="s" to="E_3.s"/>
  <outport name="E1" from="E_1.E"/> <outport name="dE1" from="E_1.dE"/> <outport name="ddE1" from="E_1.ddE"/>
  <outport name="E2" from="E_2.E"/> <outport name="dE2" from="E_2.dE"/> <outport name="ddE2" from="E_2.ddE"/>
  <outport name="E3" from="E_3.E"/> <outport name="dE3" from="E_3.dE"/> <outport name="ddE3" from="E_3.ddE"/>
</diagram>
