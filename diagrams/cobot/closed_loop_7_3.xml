<?xml version="1.0"?>
<!-- Closed loop of chapter 7 in simulation: the cobot plant of SPEC Appendix B
     (proposal P-7: kinematic, three non-slipping steered wheels, one common size, pushed along
     its one free direction at U_push(t)), measured by ideal sensors sampled every
     `period` (zero-order hold), the Fig. 6.5 feedback, and ideal steering: the body-frame
     steering angles integrate the commanded body-frame rates. The initial steering angles are
     the nominal reference angles atan2(t_i) at s_hat(0) with l_ref (Appendix B [P]).
     Push: U_push = U1 for t < t_switch, U2 after (SPEC P-8). Not a dissertation figure: the
     experiment files include it. -->
<diagram title="Closed loop of chapter 7 (ideal steering)">
  <param name="path" type="string" value="line"/>
  <param name="a" value="0.464"/>
  <param name="c" value="1"/>
  <param name="x0" value="0.464"/>
  <param name="l_u" value="1"/>
  <param name="q0" value="[0.4536 0.0113 0.0339 0.226]"/>   <!-- [X0 Y0 theta0 l0] -->
  <param name="l_ref" value="0.2"/>
  <param name="alpha1" value="-pi/6"/>
  <param name="alpha2" value="pi/2"/>
  <param name="alpha3" value="7*pi/6"/>
  <param name="G1" value="[50 50 50]"/>
  <param name="G2" value="[20 20 20]"/>
  <param name="G3" value="10"/>
  <param name="G4" value="0"/>
  <param name="L" value="1"/>
  <param name="tangent_sign" type="string" value="none"/>
  <param name="period" value="0.001"/>            <!-- controller / sampling period [s] -->
  <param name="init_iterations" value="50"/>
  <param name="U1" value="0.1"/>                  <!-- push speed before t_switch [m/s] -->
  <param name="U2" value="0.1"/>                  <!-- push speed after t_switch [m/s] -->
  <param name="t_switch" value="4"/>              <!-- [s] -->

  <block id="push" type="Step" time="t_switch" before="U1" after="U2"/>
  <block id="plant" type="CobotPlant" q0="q0" alpha="[alpha1 alpha2 alpha3]" l_u="l_u"/>
  <block id="R_s" type="ZeroOrderHold" period="period"/>
  <block id="R_dot_s" type="ZeroOrderHold" period="period"/>
  <block id="l_s" type="ZeroOrderHold" period="period"/>
  <block id="l_dot_s" type="ZeroOrderHold" period="period"/>
  <subsystem id="ctrl" file="fig_6_5_feedback.xml" path="${path}" a="a" c="c" x0="x0" R_user="${R_user}" T_user="${T_user}" kN_user="${kN_user}" check_range="check_range"
             l_u="l_u" l_ref="l_ref" alpha1="alpha1" alpha2="alpha2" alpha3="alpha3" G1="G1"
             G2="G2" G3="G3" G4="G4" L="L" tangent_sign="${tangent_sign}" period="period"
             init_iterations="init_iterations"/>
  <connect from="push.out" to="plant.U_push"/>
  <connect from="plant.R" to="R_s.in"/>
  <connect from="plant.R_dot" to="R_dot_s.in"/>
  <connect from="plant.l" to="l_s.in"/>
  <connect from="plant.l_dot" to="l_dot_s.in"/>
  <connect from="R_s.out" to="ctrl.R_c"/>
  <connect from="R_dot_s.out" to="ctrl.R_dot"/>
  <connect from="l_s.out" to="ctrl.l_c"/>
  <connect from="l_dot_s.out" to="ctrl.l_dot"/>
  <connect from="ctrl.T_ref" to="plant.T_ref"/>

  <!-- ideal steering (Appendix B step 6) -->
  <block id="steer" type="Integrator" x0="port"/>
  <connect from="ctrl.phidot_c_cmd" to="steer.in"/>
  <connect from="ctrl.phi_c_nominal" to="steer.x0"/>
  <connect from="steer.out" to="plant.phi_c"/>

  <!-- wheel positions: actual (plant pose and size) and reference (at s_hat, l_ref) -->
  <block id="l_ref_c" type="Constant" value="l_ref"/>
  <block id="alpha_1" type="Constant" value="alpha1"/>
  <block id="E_act_1" type="Mux" widths="[1 1]"/>
  <block id="E_ref_1" type="Mux" widths="[1 1]"/>
  <block id="r_1" type="RefWheelPosition"/>
  <block id="r_ref_1" type="RefWheelPosition"/>
  <connect from="plant.l" to="E_act_1.in1"/>
  <connect from="alpha_1.out" to="E_act_1.in2"/>
  <connect from="l_ref_c.out" to="E_ref_1.in1"/>
  <connect from="alpha_1.out" to="E_ref_1.in2"/>
  <connect from="plant.R" to="r_1.R"/>
  <connect from="E_act_1.out" to="r_1.E"/>
  <connect from="ctrl.R_ref" to="r_ref_1.R"/>
  <connect from="E_ref_1.out" to="r_ref_1.E"/>
  <outport name="r1" from="r_1.r_i"/>
  <outport name="r1_ref" from="r_ref_1.r_i"/>
  <block id="alpha_2" type="Constant" value="alpha2"/>
  <block id="E_act_2" type="Mux" widths="[1 1]"/>
  <block id="E_ref_2" type="Mux" widths="[1 1]"/>
  <block id="r_2" type="RefWheelPosition"/>
  <block id="r_ref_2" type="RefWheelPosition"/>
  <connect from="plant.l" to="E_act_2.in1"/>
  <connect from="alpha_2.out" to="E_act_2.in2"/>
  <connect from="l_ref_c.out" to="E_ref_2.in1"/>
  <connect from="alpha_2.out" to="E_ref_2.in2"/>
  <connect from="plant.R" to="r_2.R"/>
  <connect from="E_act_2.out" to="r_2.E"/>
  <connect from="ctrl.R_ref" to="r_ref_2.R"/>
  <connect from="E_ref_2.out" to="r_ref_2.E"/>
  <outport name="r2" from="r_2.r_i"/>
  <outport name="r2_ref" from="r_ref_2.r_i"/>
  <block id="alpha_3" type="Constant" value="alpha3"/>
  <block id="E_act_3" type="Mux" widths="[1 1]"/>
  <block id="E_ref_3" type="Mux" widths="[1 1]"/>
  <block id="r_3" type="RefWheelPosition"/>
  <block id="r_ref_3" type="RefWheelPosition"/>
  <connect from="plant.l" to="E_act_3.in1"/>
  <connect from="alpha_3.out" to="E_act_3.in2"/>
  <connect from="l_ref_c.out" to="E_ref_3.in1"/>
  <connect from="alpha_3.out" to="E_ref_3.in2"/>
  <connect from="plant.R" to="r_3.R"/>
  <connect from="E_act_3.out" to="r_3.E"/>
  <connect from="ctrl.R_ref" to="r_ref_3.R"/>
  <connect from="E_ref_3.out" to="r_ref_3.E"/>
  <outport name="r3" from="r_3.r_i"/>
  <outport name="r3_ref" from="r_ref_3.r_i"/>

  <outport name="U_push" from="push.out"/>
  <outport name="R" from="plant.R"/>
  <outport name="l" from="plant.l"/>
  <outport name="R_dot" from="plant.R_dot"/>
  <outport name="phi" from="plant.phi"/>               <!-- world steering angles [3] -->
  <outport name="phi_c" from="steer.out"/>               <!-- body-frame steering angles [3] -->
  <outport name="phi_c_ref" from="ctrl.phi_c_ref"/>      <!-- reference body angles [3] -->
  <outport name="phi_ref" from="ctrl.phi_nominal"/>      <!-- reference world angles [3] -->
  <outport name="phidot_c_cmd" from="ctrl.phidot_c_cmd"/>  <!-- commanded body rates [3] -->
  <outport name="phidot_c_meas" from="ctrl.phidot_c_cmd"/>   <!-- measured body rates [3] -->
  <outport name="s_hat" from="ctrl.s_hat"/>
  <outport name="R_ref" from="ctrl.R_ref"/>
  <outport name="U" from="ctrl.U"/>
  <outport name="l_ref" from="l_ref_c.out"/>

  <!-- path=user: R(s) = [X, Y, l_u theta] as three expressions in s; T and kN are derived from
       it ("derived"), or compared with it by `blocksim check` when written -->
  <param name="R_user" type="string" value="0.464, s, 0"/>
  <param name="T_user" type="string" value="derived"/>
  <param name="kN_user" type="string" value="derived"/>
  <param name="check_range" value="[0 1]"/>           <!-- path=user: s range checked [m] -->
</diagram>
