<?xml version="1.0"?>
<!-- Fig. 5.6: reference wheel position of one wheel, the vector sum of the workspace and the
     resize-space positions: r_i,r = L_i(R, E_i) = [X, Y] + l_i e_r,i (5.1)-(5.2) = S-73. -->
<diagram figure="5.6" title="Reference wheel position">
  <param name="geometry" type="string" value="prototype"/>  <!-- prototype | offset -->
  <param name="d" value="0"/>                                <!-- offset geometry [m] -->
  <param name="l_u" value="1"/>
  <inport name="R"/>
  <inport name="E"/>
  <block id="ref" type="RefWheelPosition" geometry="${geometry}" d="d" l_u="l_u"/>
  <connect from="R" to="ref.R"/>
  <connect from="E" to="ref.E"/>
  <outport name="r_ref" from="ref.r_i"/>
</diagram>
