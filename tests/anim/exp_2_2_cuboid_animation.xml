<?xml version="1.0"?>
<!-- A copy of diagrams/arm/exp_2_2_cuboid_transform.xml (without its figure) that declares the
     cuboid animation, for tests/anim/scene_test.cpp.
     Doc B section 2.2 (Fig. 2.3; SPEC 8.1 K-5): the cuboid a x b x c with its origin at P_0 as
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

  <!-- the cuboid before (P_s) and after (P_n) the transform; no DhChain: no arm is drawn -->
  <animation id="anim_2_2" kind="arm" cuboid="P_s" cuboid_after="P_n"/>
</diagram>
