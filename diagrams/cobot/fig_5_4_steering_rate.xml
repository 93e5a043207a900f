<?xml version="1.0"?>
<!-- Fig. 5.4: steering-rate computation for one wheel (SPEC 4.4). Inner frame "kinematics of
     the cobot": wheel tangent t_i (4.6) and speed ratio sigma_i = ds/ds_i ((4.13) corrected,
     ER-1), wheel curvature kappa_i n_i (4.25)-(4.31), wheel speed u_i = U / sigma_i ((4.14)
     corrected, ER-2), steering rate phidot_i = u_i t_i x kappa_i n_i (4.1). Outside it, for
     checking only: the reference wheel position (Fig. 5.6) and the reference steering angle
     atan2(t_i) (wrapped to (-pi, pi], S-75) and unwrapped (S-76).
     In the dissertation the reference generators of Fig. 5.2/5.3 sit inside this figure's outer
     frame; here they are inputs, so an experiment chooses them without editing this file. -->
<diagram figure="5.4" title="Steering-rate computation (one wheel)">
  <param name="geometry" type="string" value="prototype"/>
  <param name="d" value="0"/>
  <param name="l_u" value="1"/>
  <inport name="R"/> <inport name="T"/> <inport name="kN"/>
  <inport name="E"/> <inport name="dE"/> <inport name="ddE"/>
  <inport name="U"/>
  <block id="tan" type="WheelTangent" geometry="${geometry}" d="d" l_u="l_u"/>
  <block id="curv" type="WheelCurvature" geometry="${geometry}" d="d" l_u="l_u"/>
  <block id="speed" type="WheelSpeed"/>
  <block id="rate" type="SteeringRate"/>
  <block id="t_split" type="Demux" outputs="2"/>
  <block id="angle" type="Atan2"/>
  <block id="unwrap" type="Unwrap"/>
  <subsystem id="ref" file="fig_5_6_reference_wheel.xml" geometry="${geometry}" d="d" l_u="l_u"/>
  <connect from="R" to="tan.R"/> <connect from="T" to="tan.T"/>
  <connect from="E" to="tan.E"/> <connect from="dE" to="tan.dE"/>
  <connect from="R" to="curv.R"/> <connect from="T" to="curv.T"/> <connect from="kN" to="curv.kN"/>
  <connect from="E" to="curv.E"/> <connect from="dE" to="curv.dE"/> <connect from="ddE" to="curv.ddE"/>
  <connect from="U" to="speed.U"/>
  <connect from="tan.sigma_i" to="speed.sigma_i"/>
  <connect from="speed.u_i" to="rate.u_i"/>
  <connect from="tan.t_i" to="rate.t_i"/>
  <connect from="curv.kn_i" to="rate.kn_i"/>
  <connect from="tan.t_i" to="t_split.in"/>
  <connect from="t_split.out2" to="angle.in1"/>   <!-- atan2(t_y, t_x) -->
  <connect from="t_split.out1" to="angle.in2"/>
  <connect from="angle.out" to="unwrap.in"/>
  <connect from="R" to="ref.R"/>
  <connect from="E" to="ref.E"/>
  <outport name="phi_dot" from="rate.phi_dot_i"/>
  <outport name="u" from="speed.u_i"/>
  <outport name="t" from="tan.t_i"/>
  <outport name="kn" from="curv.kn_i"/>
  <outport name="sigma" from="tan.sigma_i"/>
  <outport name="r_ref" from="ref.r_ref"/>
  <outport name="phi_atan2" from="angle.out"/>
  <outport name="phi_ref" from="unwrap.out"/>
</diagram>
