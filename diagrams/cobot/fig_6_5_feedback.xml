<?xml version="1.0"?>
<!-- Fig. 6.5: combined feedback for the steering rate (SPEC 4.9). From the measured pose R_c,
     its rate R_dot and the size l_c (with its rate), the arc-length estimator (6.1) finds the
     reference point s_hat; the workspace compensation (6.2) bends the reference curvature,
     kN -> kN + dkN, and the resize compensation (6.5) the resize acceleration,
     E'' -> E'' + d(E''); the steering-rate computation of chapter 4 (closed form, SPEC 2.9,
     Jacobians at the reference configuration [I]) turns them into world steering rates, which
     go to the body frame with the measured angular rate (S-67). Errors are reference minus
     actual. The size reference is the constant l_ref of chapter 7. G4 = 0 is the printed
     law (6.5); G4 > 0 adds a damping term the dissertation does not have (SPEC A.5). -->
<diagram figure="6.5" title="Combined feedback for the steering rate">
  <param name="path" type="string" value="line"/>
  <param name="a" value="0.464"/>
  <param name="c" value="1"/>
  <param name="x0" value="0.464"/>
  <param name="l_u" value="1"/>
  <param name="l_ref" value="0.2"/>                   <!-- size reference [m] -->
  <param name="alpha1" value="-pi/6"/>
  <param name="alpha2" value="pi/2"/>
  <param name="alpha3" value="7*pi/6"/>
  <param name="G1" value="[50 50 50]"/>               <!-- (6.2) position gains -->
  <param name="G2" value="[20 20 20]"/>               <!-- (6.2) tangent gains -->
  <param name="G3" value="10"/>                       <!-- (6.5) resize gain (ER-16: +10) -->
  <param name="G4" value="0"/>                        <!-- resize damping (not in the thesis) -->
  <param name="L" value="1"/>                         <!-- unit constant [m], SPEC P-9 -->
  <param name="tangent_sign" type="string" value="none"/>   <!-- none | U (SPEC C.6) -->
  <param name="period" value="0.001"/>                <!-- estimator sample time [s] -->
  <param name="init_iterations" value="50"/>          <!-- start at the fixed point (App. B) -->
  <inport name="R_c"/>     <!-- measured pose [X, Y, l_u theta] -->
  <inport name="R_dot"/>   <!-- measured pose rate -->
  <inport name="l_c"/>     <!-- measured size -->
  <inport name="l_dot"/>   <!-- measured size rate -->

  <block id="est" type="ArcLengthEstimator" period="period" init_iterations="init_iterations"
         path="${path}" a="a" c="c" x0="x0" l_u="l_u" R="${R_user}" T="${T_user}" kN="${kN_user}" check_range="check_range"/>
  <block id="motion" type="MeasuredMotion"/>
  <block id="wfb" type="WorkspaceFeedback" G1="G1" G2="G2" L="L" tangent_sign="${tangent_sign}"/>
  <block id="kN_cmd" type="Sum" signs="++"/>
  <block id="T3" type="Selector" indices="3"/>
  <block id="theta_dot" type="Gain" k="1/l_u"/>
  <block id="R3" type="Selector" indices="3"/>
  <block id="theta" type="Gain" k="1/l_u"/>
  <block id="R3_ref" type="Selector" indices="3"/>
  <block id="theta_ref" type="Gain" k="1/l_u"/>
  <connect from="R_c" to="est.R_c"/>
  <connect from="R_dot" to="motion.R_dot"/>
  <connect from="est.T_ref" to="motion.T_ref"/>
  <connect from="est.R_ref" to="wfb.R_ref"/>
  <connect from="est.T_ref" to="wfb.T_ref"/>
  <connect from="R_c" to="wfb.R_c"/>
  <connect from="motion.T_c" to="wfb.T_c"/>
  <connect from="motion.U" to="wfb.U"/>
  <connect from="est.kN_ref" to="kN_cmd.in1"/>
  <connect from="wfb.dkN" to="kN_cmd.in2"/>
  <connect from="R_dot" to="T3.in"/>
  <connect from="T3.out" to="theta_dot.in"/>
  <connect from="R_c" to="R3.in"/>
  <connect from="R3.out" to="theta.in"/>
  <connect from="est.R_ref" to="R3_ref.in"/>
  <connect from="R3_ref.out" to="theta_ref.in"/>

  <!-- wheel 1: resize reference and feedback, steering rate, body frame -->
  <block id="E_ref_1" type="ConstantSize" l="l_ref" alpha="alpha1"/>
  <block id="E_c_1" type="MeasuredResize" alpha="alpha1"/>
  <block id="rfb_1" type="ResizeFeedback" G3="G3" G4="G4" L="L"/>
  <block id="ddE_cmd_1" type="Sum" signs="++"/>
  <block id="kin_1" type="WheelKinematics" l_u="l_u"/>
  <block id="to_body_1" type="Sum" signs="+-"/>
  <block id="ic_1" type="Sum" signs="+-"/>
  <block id="ref_c_1" type="Sum" signs="+-"/>
  <connect from="est.s_hat" to="E_ref_1.s"/>
  <connect from="l_c" to="E_c_1.l_c"/>
  <connect from="l_dot" to="E_c_1.l_dot"/>
  <connect from="motion.U" to="E_c_1.U"/>
  <connect from="E_ref_1.E" to="rfb_1.E_ref"/>
  <connect from="E_c_1.E_c" to="rfb_1.E_c"/>
  <connect from="E_ref_1.dE" to="rfb_1.dE_ref"/>
  <connect from="E_c_1.dE_c" to="rfb_1.dE_c"/>
  <connect from="E_ref_1.ddE" to="ddE_cmd_1.in1"/>
  <connect from="rfb_1.ddE_fb" to="ddE_cmd_1.in2"/>
  <connect from="est.R_ref" to="kin_1.R"/>
  <connect from="est.T_ref" to="kin_1.T"/>
  <connect from="kN_cmd.out" to="kin_1.kN"/>
  <connect from="E_ref_1.E" to="kin_1.E"/>
  <connect from="E_ref_1.dE" to="kin_1.dE"/>
  <connect from="ddE_cmd_1.out" to="kin_1.ddE"/>
  <connect from="motion.U" to="kin_1.U"/>
  <connect from="kin_1.phi_dot_i" to="to_body_1.in1"/>
  <connect from="theta_dot.out" to="to_body_1.in2"/>
  <connect from="kin_1.phi_i" to="ic_1.in1"/>
  <connect from="theta.out" to="ic_1.in2"/>
  <connect from="kin_1.phi_i" to="ref_c_1.in1"/>
  <connect from="theta_ref.out" to="ref_c_1.in2"/>

  <!-- wheel 2: resize reference and feedback, steering rate, body frame -->
  <block id="E_ref_2" type="ConstantSize" l="l_ref" alpha="alpha2"/>
  <block id="E_c_2" type="MeasuredResize" alpha="alpha2"/>
  <block id="rfb_2" type="ResizeFeedback" G3="G3" G4="G4" L="L"/>
  <block id="ddE_cmd_2" type="Sum" signs="++"/>
  <block id="kin_2" type="WheelKinematics" l_u="l_u"/>
  <block id="to_body_2" type="Sum" signs="+-"/>
  <block id="ic_2" type="Sum" signs="+-"/>
  <block id="ref_c_2" type="Sum" signs="+-"/>
  <connect from="est.s_hat" to="E_ref_2.s"/>
  <connect from="l_c" to="E_c_2.l_c"/>
  <connect from="l_dot" to="E_c_2.l_dot"/>
  <connect from="motion.U" to="E_c_2.U"/>
  <connect from="E_ref_2.E" to="rfb_2.E_ref"/>
  <connect from="E_c_2.E_c" to="rfb_2.E_c"/>
  <connect from="E_ref_2.dE" to="rfb_2.dE_ref"/>
  <connect from="E_c_2.dE_c" to="rfb_2.dE_c"/>
  <connect from="E_ref_2.ddE" to="ddE_cmd_2.in1"/>
  <connect from="rfb_2.ddE_fb" to="ddE_cmd_2.in2"/>
  <connect from="est.R_ref" to="kin_2.R"/>
  <connect from="est.T_ref" to="kin_2.T"/>
  <connect from="kN_cmd.out" to="kin_2.kN"/>
  <connect from="E_ref_2.E" to="kin_2.E"/>
  <connect from="E_ref_2.dE" to="kin_2.dE"/>
  <connect from="ddE_cmd_2.out" to="kin_2.ddE"/>
  <connect from="motion.U" to="kin_2.U"/>
  <connect from="kin_2.phi_dot_i" to="to_body_2.in1"/>
  <connect from="theta_dot.out" to="to_body_2.in2"/>
  <connect from="kin_2.phi_i" to="ic_2.in1"/>
  <connect from="theta.out" to="ic_2.in2"/>
  <connect from="kin_2.phi_i" to="ref_c_2.in1"/>
  <connect from="theta_ref.out" to="ref_c_2.in2"/>

  <!-- wheel 3: resize reference and feedback, steering rate, body frame -->
  <block id="E_ref_3" type="ConstantSize" l="l_ref" alpha="alpha3"/>
  <block id="E_c_3" type="MeasuredResize" alpha="alpha3"/>
  <block id="rfb_3" type="ResizeFeedback" G3="G3" G4="G4" L="L"/>
  <block id="ddE_cmd_3" type="Sum" signs="++"/>
  <block id="kin_3" type="WheelKinematics" l_u="l_u"/>
  <block id="to_body_3" type="Sum" signs="+-"/>
  <block id="ic_3" type="Sum" signs="+-"/>
  <block id="ref_c_3" type="Sum" signs="+-"/>
  <connect from="est.s_hat" to="E_ref_3.s"/>
  <connect from="l_c" to="E_c_3.l_c"/>
  <connect from="l_dot" to="E_c_3.l_dot"/>
  <connect from="motion.U" to="E_c_3.U"/>
  <connect from="E_ref_3.E" to="rfb_3.E_ref"/>
  <connect from="E_c_3.E_c" to="rfb_3.E_c"/>
  <connect from="E_ref_3.dE" to="rfb_3.dE_ref"/>
  <connect from="E_c_3.dE_c" to="rfb_3.dE_c"/>
  <connect from="E_ref_3.ddE" to="ddE_cmd_3.in1"/>
  <connect from="rfb_3.ddE_fb" to="ddE_cmd_3.in2"/>
  <connect from="est.R_ref" to="kin_3.R"/>
  <connect from="est.T_ref" to="kin_3.T"/>
  <connect from="kN_cmd.out" to="kin_3.kN"/>
  <connect from="E_ref_3.E" to="kin_3.E"/>
  <connect from="E_ref_3.dE" to="kin_3.dE"/>
  <connect from="ddE_cmd_3.out" to="kin_3.ddE"/>
  <connect from="motion.U" to="kin_3.U"/>
  <connect from="kin_3.phi_dot_i" to="to_body_3.in1"/>
  <connect from="theta_dot.out" to="to_body_3.in2"/>
  <connect from="kin_3.phi_i" to="ic_3.in1"/>
  <connect from="theta.out" to="ic_3.in2"/>
  <connect from="kin_3.phi_i" to="ref_c_3.in1"/>
  <connect from="theta_ref.out" to="ref_c_3.in2"/>

  <block id="cmd" type="Mux" widths="[1 1 1]"/>
  <block id="cmd_world" type="Mux" widths="[1 1 1]"/>
  <block id="phi_nominal" type="Mux" widths="[1 1 1]"/>
  <block id="phi_c_nominal" type="Mux" widths="[1 1 1]"/>
  <block id="phi_c_ref" type="Mux" widths="[1 1 1]"/>
  <connect from="to_body_1.out" to="cmd.in1"/>
  <connect from="kin_1.phi_dot_i" to="cmd_world.in1"/>
  <connect from="kin_1.phi_i" to="phi_nominal.in1"/>
  <connect from="ic_1.out" to="phi_c_nominal.in1"/>
  <connect from="ref_c_1.out" to="phi_c_ref.in1"/>
  <connect from="to_body_2.out" to="cmd.in2"/>
  <connect from="kin_2.phi_dot_i" to="cmd_world.in2"/>
  <connect from="kin_2.phi_i" to="phi_nominal.in2"/>
  <connect from="ic_2.out" to="phi_c_nominal.in2"/>
  <connect from="ref_c_2.out" to="phi_c_ref.in2"/>
  <connect from="to_body_3.out" to="cmd.in3"/>
  <connect from="kin_3.phi_dot_i" to="cmd_world.in3"/>
  <connect from="kin_3.phi_i" to="phi_nominal.in3"/>
  <connect from="ic_3.out" to="phi_c_nominal.in3"/>
  <connect from="ref_c_3.out" to="phi_c_ref.in3"/>

  <outport name="phidot_c_cmd" from="cmd.out"/>        <!-- body-frame steering rates [3] -->
  <outport name="phidot_cmd" from="cmd_world.out"/>    <!-- world steering rates [3] -->
  <outport name="phi_nominal" from="phi_nominal.out"/> <!-- atan2(t_i) at the reference [3] -->
  <outport name="phi_c_nominal" from="phi_c_nominal.out"/>  <!-- minus the measured theta [3]:
       the body-frame angles that point the wheels along the reference (initial condition) -->
  <outport name="phi_c_ref" from="phi_c_ref.out"/>  <!-- minus theta_ref [3]: the reference
       body-frame steering angles (crosses of Fig. 7.9 / 7.15) -->
  <outport name="s_hat" from="est.s_hat"/>
  <outport name="R_ref" from="est.R_ref"/>
  <outport name="T_ref" from="est.T_ref"/>
  <outport name="U" from="motion.U"/>
  <outport name="T_c" from="motion.T_c"/>
  <outport name="dkN" from="wfb.dkN"/>
  <outport name="theta_dot" from="theta_dot.out"/>

  <!-- path=user: R(s) = [X, Y, l_u theta] as three expressions in s; T and kN are derived from
       it ("derived"), or compared with it by `blocksim check` when written -->
  <param name="R_user" type="string" value="0.464, s, 0"/>
  <param name="T_user" type="string" value="derived"/>
  <param name="kN_user" type="string" value="derived"/>
  <param name="check_range" value="[0 1]"/>           <!-- path=user: s range checked [m] -->
</diagram>
