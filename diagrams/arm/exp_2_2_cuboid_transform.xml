<?xml version="1.0"?>
<!-- Doc B section 2.2 (Fig. 2.3; SPEC 8.1 K-5): the cuboid a x b x c with its origin at P_0 as
     a 4 x 8 object matrix, moved by T = [R k; 0 1] (K-3) with R = R_RPY(30, 20, 10 deg) (K-11):
     [Object]_n = T [Object]_s. Shown in two projections; columns P_0..P_7 are P_s[r][c] and
     P_n[r][c] (row r = x, y, z, 1). -->
<diagram name="exp_2_2_cuboid_transform" title="E-2.2: a cuboid moved by a homogeneous transform"
         t_end="0.01" solver="rk4" step="0.01" output_step="0.01">
  <block id="cuboid" type="CuboidSource" a="0.3" b="0.2" c="0.1"/>
  <block id="angles" type="Constant" value="[30*pi/180 20*pi/180 10*pi/180]"/>
  <block id="rpy" type="EulerToRotation" convention="rpy"/>
  <block id="k" type="Constant" value="[0.4 0.2 0.1]"/>
  <block id="T" type="MakeTransform"/>
  <block id="move" type="ApplyTransform"/>
  <connect from="angles.out" to="rpy.angles"/>
  <connect from="rpy.R" to="T.R"/>
  <connect from="k.out" to="T.k"/>
  <connect from="T.T" to="move.T"/>
  <connect from="cuboid.out" to="move.in"/>
  <!-- logged columns (contract): P_s[r][c] start, P_n[r][c] moved, T[r][c]. -->
  <log signal="cuboid.out" name="P_s"/>
  <log signal="move.out" name="P_n"/>
  <log signal="T.T" name="T"/>

  <figure id="fig_2_3_cuboid_transform" number="2.3" caption="Cuboid before and after a transform, [Object]_n = T [Object]_s"
          layout="1x2" size="1200x700" note="a x b x c = 0.3 x 0.2 x 0.1 m; T: RPY (30, 20, 10) deg, k = (0.4, 0.2, 0.1) m">
    <panel xlabel="x [m]" ylabel="y [m]" aspect="equal" legend="below">
      <polygon x="P_s[1][1] P_s[1][2] P_s[1][3] P_s[1][4]" y="P_s[2][1] P_s[2][2] P_s[2][3] P_s[2][4]" every="1000" style="dashed" color="#777777" width="2" title="[Object]_s (start)"/>
      <polygon x="P_s[1][5] P_s[1][6] P_s[1][7] P_s[1][8]" y="P_s[2][5] P_s[2][6] P_s[2][7] P_s[2][8]" every="1000" style="dashed" color="#777777" width="2"/>
      <polygon x="P_s[1][1] P_s[1][5]" y="P_s[2][1] P_s[2][5]" every="1000" style="dashed" color="#777777" width="2"/>
      <polygon x="P_s[1][2] P_s[1][6]" y="P_s[2][2] P_s[2][6]" every="1000" style="dashed" color="#777777" width="2"/>
      <polygon x="P_s[1][3] P_s[1][7]" y="P_s[2][3] P_s[2][7]" every="1000" style="dashed" color="#777777" width="2"/>
      <polygon x="P_s[1][4] P_s[1][8]" y="P_s[2][4] P_s[2][8]" every="1000" style="dashed" color="#777777" width="2"/>
      <polygon x="P_n[1][1] P_n[1][2] P_n[1][3] P_n[1][4]" y="P_n[2][1] P_n[2][2] P_n[2][3] P_n[2][4]" every="1000" style="line" color="#d62728" width="2" title="[Object]_n = T [Object]_s"/>
      <polygon x="P_n[1][5] P_n[1][6] P_n[1][7] P_n[1][8]" y="P_n[2][5] P_n[2][6] P_n[2][7] P_n[2][8]" every="1000" style="line" color="#d62728" width="2"/>
      <polygon x="P_n[1][1] P_n[1][5]" y="P_n[2][1] P_n[2][5]" every="1000" style="line" color="#d62728" width="2"/>
      <polygon x="P_n[1][2] P_n[1][6]" y="P_n[2][2] P_n[2][6]" every="1000" style="line" color="#d62728" width="2"/>
      <polygon x="P_n[1][3] P_n[1][7]" y="P_n[2][3] P_n[2][7]" every="1000" style="line" color="#d62728" width="2"/>
      <polygon x="P_n[1][4] P_n[1][8]" y="P_n[2][4] P_n[2][8]" every="1000" style="line" color="#d62728" width="2"/>
    </panel>
    <panel xlabel="x [m]" ylabel="z [m]" aspect="equal" legend="below">
      <polygon x="P_s[1][1] P_s[1][2] P_s[1][3] P_s[1][4]" y="P_s[3][1] P_s[3][2] P_s[3][3] P_s[3][4]" every="1000" style="dashed" color="#777777" width="2" title="[Object]_s (start)"/>
      <polygon x="P_s[1][5] P_s[1][6] P_s[1][7] P_s[1][8]" y="P_s[3][5] P_s[3][6] P_s[3][7] P_s[3][8]" every="1000" style="dashed" color="#777777" width="2"/>
      <polygon x="P_s[1][1] P_s[1][5]" y="P_s[3][1] P_s[3][5]" every="1000" style="dashed" color="#777777" width="2"/>
      <polygon x="P_s[1][2] P_s[1][6]" y="P_s[3][2] P_s[3][6]" every="1000" style="dashed" color="#777777" width="2"/>
      <polygon x="P_s[1][3] P_s[1][7]" y="P_s[3][3] P_s[3][7]" every="1000" style="dashed" color="#777777" width="2"/>
      <polygon x="P_s[1][4] P_s[1][8]" y="P_s[3][4] P_s[3][8]" every="1000" style="dashed" color="#777777" width="2"/>
      <polygon x="P_n[1][1] P_n[1][2] P_n[1][3] P_n[1][4]" y="P_n[3][1] P_n[3][2] P_n[3][3] P_n[3][4]" every="1000" style="line" color="#d62728" width="2" title="[Object]_n = T [Object]_s"/>
      <polygon x="P_n[1][5] P_n[1][6] P_n[1][7] P_n[1][8]" y="P_n[3][5] P_n[3][6] P_n[3][7] P_n[3][8]" every="1000" style="line" color="#d62728" width="2"/>
      <polygon x="P_n[1][1] P_n[1][5]" y="P_n[3][1] P_n[3][5]" every="1000" style="line" color="#d62728" width="2"/>
      <polygon x="P_n[1][2] P_n[1][6]" y="P_n[3][2] P_n[3][6]" every="1000" style="line" color="#d62728" width="2"/>
      <polygon x="P_n[1][3] P_n[1][7]" y="P_n[3][3] P_n[3][7]" every="1000" style="line" color="#d62728" width="2"/>
      <polygon x="P_n[1][4] P_n[1][8]" y="P_n[3][4] P_n[3][8]" every="1000" style="line" color="#d62728" width="2"/>
    </panel>
  </figure>
  <!-- The cuboid before (P_s, dashed) and after the transform (P_n); the 10 ms run shown over
       10 s of video. -->
  <animation id="anim_2_2" kind="arm" fps="30" speed="0.001" cuboid="P_s" cuboid_after="P_n"/>
</diagram>
