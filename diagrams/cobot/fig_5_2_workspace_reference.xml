<?xml version="1.0"?>
<!-- Fig. 5.2: workspace reference generator. From the arc length s it gives the reference
     position R(s) = [X, Y, l_u theta], the unit tangent T = dR/ds and the curvature vector
     kN = d2R/ds2 (SPEC 4.2): straight line (5.64)-(5.66) = S-57, helix (5.67)-(5.69) = S-58, or
     a user path R_user in s (T, kN derived from it exactly, or, when written, compared with
     the derived ones by `blocksim check`). The path kind is the string parameter `path`. -->
<diagram figure="5.2" title="Workspace reference generator">
  <param name="path" type="string" value="helix"/>  <!-- line | helix | user -->
  <param name="a" value="0.464"/>                     <!-- helix radius [m] -->
  <param name="c" value="1"/>                         <!-- helix self-rotation factor [-] -->
  <param name="x0" value="0.464"/>                    <!-- line: start point [m] -->
  <param name="y0" value="0"/>
  <param name="heading" value="pi/2"/>                <!-- line: direction of travel [rad] -->
  <param name="theta0" value="0"/>                    <!-- line: constant orientation [rad] -->
  <param name="l_u" value="1"/>                       <!-- unit constant [m/rad] -->
  <param name="R_user" type="string" value="0.464, s, 0"/>
  <param name="T_user" type="string" value="derived"/>   <!-- or dR/ds, compared -->
  <param name="kN_user" type="string" value="derived"/>  <!-- or d2R/ds2, compared -->
  <param name="check_range" value="[0 1]"/>           <!-- user path: s range checked [m] -->
  <inport name="s"/>
  <block id="ref" type="WorkspaceReference" path="${path}" a="a" c="c" x0="x0" y0="y0"
         heading="heading" theta0="theta0" l_u="l_u" R="${R_user}" T="${T_user}"
         kN="${kN_user}" check_range="check_range"/>
  <connect from="s" to="ref.s"/>
  <outport name="R" from="ref.R"/>
  <outport name="T" from="ref.T"/>
  <outport name="kN" from="ref.kN"/>
</diagram>
