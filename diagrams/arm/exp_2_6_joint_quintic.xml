<?xml version="1.0"?>
<!-- Doc B section 2.6 (SPEC 8.4): the same two taught configurations as E-2.7, planned in
     joint space with the quintic K-14 (zero end velocities and accelerations), for comparison
     with the Cartesian plan of Fig. 2.14: the drives (fig_2_14_drives.xml) follow the joint
     trajectory, and the TCP path (FK of the actual joints, provisional KR 125 table SPEC 8.6)
     is then not a straight line. -->
<diagram name="exp_2_6_joint_quintic" title="E-2.6: joint-space quintic move of the KR 125"
         t_end="5" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.01">
  <!-- PROVISIONAL DH table of the KUKA (I)R 125 (SPEC 8.6; see fig_2_14_kuka_pipeline.xml):
       a [m], alpha [deg], d [m], theta_off [deg], direction, A min, A max [deg]. -->
  <param name="dh" value="[0.410 -90  0.865    0 -1 -185 185;
                           1.000   0  0        0  1 -130   3;
                           0.045  90  0      -90  1 -120 148;
                           0     -90 -1.000    0  1 -350 350;
                           0      90  0        0  1 -120 120;
                           0     180 -0.210  180  1 -350 350]"/>
  <param name="q_start" value="[-20 -80 100 0 40 0]"/>
  <param name="q_end" value="[25 -60 70 10 50 -10]"/>
  <param name="t0" value="0.5"/>
  <param name="tf" value="3"/>
  <block id="storage" type="CartesianPointStorage" dh="dh" angles="deg" q_start="q_start"
         q_end="q_end"/>
  <block id="planner" type="QuinticTrajectory" ports="q0 qf" tf="tf" t0="t0"/>
  <subsystem id="drives" file="fig_2_14_drives.xml" kp="50" q_start="q_start"/>
  <block id="fk_ref" type="DhChain" dh="dh" angles="deg"/>
  <block id="fk" type="DhChain" dh="dh" angles="deg"/>
  <block id="check" type="PositionErrorCheck" tol="1e-4"/>
  <connect from="storage.q_start" to="planner.q0"/>
  <connect from="storage.q_end" to="planner.qf"/>
  <connect from="planner.q" to="drives.q_ref"/>
  <connect from="planner.q" to="fk_ref.q"/>
  <connect from="drives.q" to="fk.q"/>
  <connect from="fk_ref.p" to="check.p_ref"/>
  <connect from="fk.p" to="check.p"/>
  <!-- logged columns (contract): as E-2.7 (p, p_ref = FK of the planned joints, q, q_ref, err,
       match), plus the straight line between the stored points: p_start, p_end. -->
  <log signal="fk.p" name="p"/>
  <log signal="fk_ref.p" name="p_ref"/>
  <log signal="drives.q" name="q"/>
  <log signal="planner.q" name="q_ref"/>
  <log signal="check.err" name="err"/>
  <log signal="check.match" name="match"/>
  <log signal="storage.p_start" name="p_start"/>
  <log signal="storage.p_end" name="p_end"/>

  <figure id="fig_2_6_joint_path" number="2.14" caption="Joint-space quintic move: TCP path vs the straight line"
          layout="2x2" size="1100x900"
          note="dashed: straight line between the stored points; the joint-space plan leaves it">
    <panel xlabel="x [m]" ylabel="y [m]" aspect="equal">
      <series x="p_start[1] + (p_end[1]-p_start[1])*(t/5)" y="p_start[2] + (p_end[2]-p_start[2])*(t/5)" style="dashed" color="#777777" title="straight line"/>
      <series x="p_ref[1]" y="p_ref[2]" width="3" color="#999999" title="planned (FK of the plan)"/>
      <series x="p[1]" y="p[2]" style="cross" every="20" color="#d62728" title="actual"/>
    </panel>
    <panel xlabel="x [m]" ylabel="z [m]">
      <series x="p_start[1] + (p_end[1]-p_start[1])*(t/5)" y="p_start[3] + (p_end[3]-p_start[3])*(t/5)" style="dashed" color="#777777"/>
      <series x="p_ref[1]" y="p_ref[3]" width="3" color="#999999"/>
      <series x="p[1]" y="p[3]" style="cross" every="20" color="#d62728"/>
    </panel>
    <panel xlabel="y [m]" ylabel="z [m]">
      <series x="p_start[2] + (p_end[2]-p_start[2])*(t/5)" y="p_start[3] + (p_end[3]-p_start[3])*(t/5)" style="dashed" color="#777777"/>
      <series x="p_ref[2]" y="p_ref[3]" width="3" color="#999999"/>
      <series x="p[2]" y="p[3]" style="cross" every="20" color="#d62728"/>
    </panel>
    <panel xlabel="t [s]" ylabel="A_i [deg]">
      <series x="t" y="q[1]*180/pi" title="A1"/>
      <series x="t" y="q[2]*180/pi" title="A2"/>
      <series x="t" y="q[3]*180/pi" title="A3"/>
      <series x="t" y="q[4]*180/pi" title="A4"/>
      <series x="t" y="q[5]*180/pi" title="A5"/>
      <series x="t" y="q[6]*180/pi" title="A6"/>
    </panel>
  </figure>

  <figure id="fig_2_6_joint_error" number="2.14" caption="Joint-space quintic move: position-error check"
          xlabel="t [s]" ylabel="|p_ref - p| [mm]" note="dotted: check tolerance 0.1 mm">
    <series x="t" y="1000*err" color="black" width="2" title="position error"/>
    <series x="t" y="0.1" style="dotted" color="#d62728" title="tolerance"/>
  </figure>
  <animation id="anim_2_6" kind="arm" fps="30" speed="0.5"/>
</diagram>
