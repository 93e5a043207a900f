<?xml version="1.0"?>
<!-- Analysis of the chapter-7 path-following error dynamics on the straight line (E-7.3L, G3):
     the closed loop of closed_loop_7_3.xml (Appendix B plant, P-7; Fig. 6.5 feedback; ideal
     steering) made continuous so that it can be linearized:
       - sensing is not sampled (the 1 ms zero-order holds are left out);
       - the arc-length estimator (6.1) / S-61 is replaced by its fixed point. On the line
         R(s) = [x0, s, 0], T = [0, 1, 0] (S-57) one step of S-61 gives
         s_hat = s + (R_c - R(s)) . T = Y_c exactly, so s_hat = Y_c here.
     The robot starts on the reference (X = x0, theta = 0, l = l_ref) with the nominal steering
     angles, which on the line are pi/2 for every wheel (a pure translation along +Y: each
     wheel moves along T, SPEC Fig 7.9), and is pushed at the constant speed U: the operating point is the reference itself
     (zero error), and since the line looks the same at every s the linearized error dynamics
     are the same at every time (linearize at t = 0). The linear model in time has the poles
     U mu, where mu are the roots in s of the linearized laws (6.2), (6.5):
       X and theta:  mu^2 + (G2/L) mu + G1/L^2 = 0        (S-62, SPEC 2.12)
       size l:       mu^2 + (G4/L) mu + G3/L^2 = 0        (S-65; G4 = 0 is the printed law)
       Y:            mu = 0 (the motion along the line)
     `blocksim report` sets the gains, the speed and the geometry to those of exp_7_3_line.xml;
     the defaults below are the same values. Not a dissertation figure. -->
<diagram name="analysis_7_3_line_error_dynamics" title="Chapter-7 error dynamics on the line"
         t_end="1" solver="cvode-bdf" rtol="1e-10" atol="1e-12" output_step="0.01">
  <param name="x0" value="0.464"/>
  <param name="l_u" value="1"/>
  <param name="l_ref" value="0.2"/>
  <param name="alpha1" value="-pi/6"/>
  <param name="alpha2" value="pi/2"/>
  <param name="alpha3" value="7*pi/6"/>
  <param name="G1" value="[50 50 50]"/>
  <param name="G2" value="[20 20 20]"/>
  <param name="G3" value="10"/>
  <param name="G4" value="0"/>
  <param name="L" value="1"/>
  <param name="U" value="0.1"/>                   <!-- push speed [m/s] -->

  <block id="push" type="Constant" value="U"/>
  <block id="plant" type="CobotPlant" q0="[x0 0 0 l_ref]" alpha="[alpha1 alpha2 alpha3]"
         l_u="l_u"/>
  <connect from="push.out" to="plant.U_push"/>
  <!-- S-61 at its fixed point on the line: s_hat = Y_c -->
  <block id="s_hat" type="Selector" indices="2"/>
  <connect from="plant.R" to="s_hat.in"/>
  <block id="ref" type="WorkspaceReference" path="line" x0="x0" l_u="l_u"/>
  <connect from="s_hat.out" to="ref.s"/>
  <connect from="ref.T" to="plant.T_ref"/>

  <block id="motion" type="MeasuredMotion"/>
  <block id="wfb" type="WorkspaceFeedback" G1="G1" G2="G2" L="L"/>
  <block id="kN_cmd" type="Sum" signs="++"/>
  <block id="T3" type="Selector" indices="3"/>
  <block id="theta_dot" type="Gain" k="1/l_u"/>
  <block id="R3" type="Selector" indices="3"/>
  <block id="theta" type="Gain" k="1/l_u"/>
  <connect from="plant.R_dot" to="motion.R_dot"/>
  <connect from="ref.T" to="motion.T_ref"/>
  <connect from="ref.R" to="wfb.R_ref"/>
  <connect from="ref.T" to="wfb.T_ref"/>
  <connect from="plant.R" to="wfb.R_c"/>
  <connect from="motion.T_c" to="wfb.T_c"/>
  <connect from="motion.U" to="wfb.U"/>
  <connect from="ref.kN" to="kN_cmd.in1"/>
  <connect from="wfb.dkN" to="kN_cmd.in2"/>
  <connect from="plant.R_dot" to="T3.in"/>
  <connect from="T3.out" to="theta_dot.in"/>
  <connect from="plant.R" to="R3.in"/>
  <connect from="R3.out" to="theta.in"/>

  <!-- wheel 1: resize feedback, steering rate, body frame; ideal steering -->
  <block id="E_ref_1" type="ConstantSize" l="l_ref" alpha="alpha1"/>
  <block id="E_c_1" type="MeasuredResize" alpha="alpha1"/>
  <block id="rfb_1" type="ResizeFeedback" G3="G3" G4="G4" L="L"/>
  <block id="ddE_cmd_1" type="Sum" signs="++"/>
  <block id="kin_1" type="WheelKinematics" l_u="l_u"/>
  <block id="to_body_1" type="Sum" signs="+-"/>
  <block id="steer_1" type="Integrator" x0="pi/2"/>
  <connect from="s_hat.out" to="E_ref_1.s"/>
  <connect from="plant.l" to="E_c_1.l_c"/>
  <connect from="plant.l_dot" to="E_c_1.l_dot"/>
  <connect from="motion.U" to="E_c_1.U"/>
  <connect from="E_ref_1.E" to="rfb_1.E_ref"/>
  <connect from="E_c_1.E_c" to="rfb_1.E_c"/>
  <connect from="E_ref_1.dE" to="rfb_1.dE_ref"/>
  <connect from="E_c_1.dE_c" to="rfb_1.dE_c"/>
  <connect from="E_ref_1.ddE" to="ddE_cmd_1.in1"/>
  <connect from="rfb_1.ddE_fb" to="ddE_cmd_1.in2"/>
  <connect from="ref.R" to="kin_1.R"/>
  <connect from="ref.T" to="kin_1.T"/>
  <connect from="kN_cmd.out" to="kin_1.kN"/>
  <connect from="E_ref_1.E" to="kin_1.E"/>
  <connect from="E_ref_1.dE" to="kin_1.dE"/>
  <connect from="ddE_cmd_1.out" to="kin_1.ddE"/>
  <connect from="motion.U" to="kin_1.U"/>
  <connect from="kin_1.phi_dot_i" to="to_body_1.in1"/>
  <connect from="theta_dot.out" to="to_body_1.in2"/>
  <connect from="to_body_1.out" to="steer_1.in"/>

  <!-- wheel 2: resize feedback, steering rate, body frame; ideal steering -->
  <block id="E_ref_2" type="ConstantSize" l="l_ref" alpha="alpha2"/>
  <block id="E_c_2" type="MeasuredResize" alpha="alpha2"/>
  <block id="rfb_2" type="ResizeFeedback" G3="G3" G4="G4" L="L"/>
  <block id="ddE_cmd_2" type="Sum" signs="++"/>
  <block id="kin_2" type="WheelKinematics" l_u="l_u"/>
  <block id="to_body_2" type="Sum" signs="+-"/>
  <block id="steer_2" type="Integrator" x0="pi/2"/>
  <connect from="s_hat.out" to="E_ref_2.s"/>
  <connect from="plant.l" to="E_c_2.l_c"/>
  <connect from="plant.l_dot" to="E_c_2.l_dot"/>
  <connect from="motion.U" to="E_c_2.U"/>
  <connect from="E_ref_2.E" to="rfb_2.E_ref"/>
  <connect from="E_c_2.E_c" to="rfb_2.E_c"/>
  <connect from="E_ref_2.dE" to="rfb_2.dE_ref"/>
  <connect from="E_c_2.dE_c" to="rfb_2.dE_c"/>
  <connect from="E_ref_2.ddE" to="ddE_cmd_2.in1"/>
  <connect from="rfb_2.ddE_fb" to="ddE_cmd_2.in2"/>
  <connect from="ref.R" to="kin_2.R"/>
  <connect from="ref.T" to="kin_2.T"/>
  <connect from="kN_cmd.out" to="kin_2.kN"/>
  <connect from="E_ref_2.E" to="kin_2.E"/>
  <connect from="E_ref_2.dE" to="kin_2.dE"/>
  <connect from="ddE_cmd_2.out" to="kin_2.ddE"/>
  <connect from="motion.U" to="kin_2.U"/>
  <connect from="kin_2.phi_dot_i" to="to_body_2.in1"/>
  <connect from="theta_dot.out" to="to_body_2.in2"/>
  <connect from="to_body_2.out" to="steer_2.in"/>

  <!-- wheel 3: resize feedback, steering rate, body frame; ideal steering -->
  <block id="E_ref_3" type="ConstantSize" l="l_ref" alpha="alpha3"/>
  <block id="E_c_3" type="MeasuredResize" alpha="alpha3"/>
  <block id="rfb_3" type="ResizeFeedback" G3="G3" G4="G4" L="L"/>
  <block id="ddE_cmd_3" type="Sum" signs="++"/>
  <block id="kin_3" type="WheelKinematics" l_u="l_u"/>
  <block id="to_body_3" type="Sum" signs="+-"/>
  <block id="steer_3" type="Integrator" x0="pi/2"/>
  <connect from="s_hat.out" to="E_ref_3.s"/>
  <connect from="plant.l" to="E_c_3.l_c"/>
  <connect from="plant.l_dot" to="E_c_3.l_dot"/>
  <connect from="motion.U" to="E_c_3.U"/>
  <connect from="E_ref_3.E" to="rfb_3.E_ref"/>
  <connect from="E_c_3.E_c" to="rfb_3.E_c"/>
  <connect from="E_ref_3.dE" to="rfb_3.dE_ref"/>
  <connect from="E_c_3.dE_c" to="rfb_3.dE_c"/>
  <connect from="E_ref_3.ddE" to="ddE_cmd_3.in1"/>
  <connect from="rfb_3.ddE_fb" to="ddE_cmd_3.in2"/>
  <connect from="ref.R" to="kin_3.R"/>
  <connect from="ref.T" to="kin_3.T"/>
  <connect from="kN_cmd.out" to="kin_3.kN"/>
  <connect from="E_ref_3.E" to="kin_3.E"/>
  <connect from="E_ref_3.dE" to="kin_3.dE"/>
  <connect from="ddE_cmd_3.out" to="kin_3.ddE"/>
  <connect from="motion.U" to="kin_3.U"/>
  <connect from="kin_3.phi_dot_i" to="to_body_3.in1"/>
  <connect from="theta_dot.out" to="to_body_3.in2"/>
  <connect from="to_body_3.out" to="steer_3.in"/>

  <block id="phi_c" type="Mux" widths="[1 1 1]"/>
  <connect from="steer_1.out" to="phi_c.in1"/>
  <connect from="steer_2.out" to="phi_c.in2"/>
  <connect from="steer_3.out" to="phi_c.in3"/>
  <connect from="phi_c.out" to="plant.phi_c"/>

  <block id="R_split" type="Demux" outputs="3"/>
  <connect from="plant.R" to="R_split.in"/>
  <log signal="R_split.out1" name="X"/>
  <log signal="R_split.out2" name="Y"/>
  <log signal="theta.out" name="theta"/>
  <log signal="plant.l" name="l"/>
</diagram>
