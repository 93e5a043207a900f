<?xml version="1.0"?>
<!-- Doc B section 2.7 with Fig. 2.14 (SPEC 4.14, 8.5): two taught configurations of the
     KR 125 (provisional DH table, SPEC 8.6) -> FK -> Cartesian point storage -> cubic planner
     per Cartesian coordinate (K-13) with the start orientation held (SPEC P-10) -> inverse
     kinematics every 1 ms -> drives (P position loop, Kp = 50 1/s, SPEC 8.6 speed limits) ->
     FK of the actual joints -> position-error check. The planned TCP path is a straight line;
     the actual TCP follows it within the bound derived in tests/diagrams/arm_pipeline_test.cpp. -->
<diagram name="exp_2_7_cartesian_cubic" title="E-2.7: Cartesian cubic move of the KR 125 through Fig. 2.14"
         t_end="5" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.01">
  <subsystem id="kuka" file="fig_2_14_kuka_pipeline.xml" q_start="[-20 -80 100 0 40 0]"
             q_end="[25 -60 70 10 50 -10]" t0="0.5" tf="3" kp="50" period="0.001"/>
  <!-- logged columns (contract): p[1..3] actual TCP, p_ref[1..3] planned TCP [m]; q[1..6],
       q_ref[1..6] actual and commanded axis values [rad]; err = |p_ref - p| [m]; match;
       ik_status[1..3] = converged, iterations, residual. -->
  <log signal="kuka.p" name="p"/>
  <log signal="kuka.p_ref" name="p_ref"/>
  <log signal="kuka.q" name="q"/>
  <log signal="kuka.q_ref" name="q_ref"/>
  <log signal="kuka.err" name="err"/>
  <log signal="kuka.check.match" name="match"/>
  <log signal="kuka.software.status" name="ik_status"/>

  <figure id="fig_2_14_cartesian_path" number="2.14" caption="Cartesian cubic move: TCP path, planned vs actual"
          layout="2x2" size="1100x900"
          note="KR 125 DH table provisional (SPEC 8.6); start orientation held (P-10); drives: P loop 50 1/s">
    <panel xlabel="x [m]" ylabel="y [m]" aspect="equal">
      <series x="p_ref[1]" y="p_ref[2]" width="3" color="#999999" title="planned"/>
      <series x="p[1]" y="p[2]" style="cross" every="20" color="#d62728" title="actual"/>
    </panel>
    <panel xlabel="x [m]" ylabel="z [m]">
      <series x="p_ref[1]" y="p_ref[3]" width="3" color="#999999" title="planned"/>
      <series x="p[1]" y="p[3]" style="cross" every="20" color="#d62728" title="actual"/>
    </panel>
    <panel xlabel="y [m]" ylabel="z [m]">
      <series x="p_ref[2]" y="p_ref[3]" width="3" color="#999999" title="planned"/>
      <series x="p[2]" y="p[3]" style="cross" every="20" color="#d62728" title="actual"/>
    </panel>
    <panel xlabel="t [s]" ylabel="distance from the planned TCP [mm]">
      <series x="t" y="1000*err" color="black" title="|p_ref - p|"/>
    </panel>
  </figure>

  <figure id="fig_2_14_cartesian_joints" number="2.14" caption="Cartesian cubic move: axis values and their limits"
          layout="3x2" size="1100x1000" xlabel="t [s]"
          note="solid: actual; dashed: IK command; dotted: SPEC 8.6 limits (provisional)">
    <panel ylabel="A1 [deg]" legend="bottom right horizontal">
      <series x="t" y="q[1]*180/pi" color="black" title="actual"/>
      <series x="t" y="q_ref[1]*180/pi" style="dashed" color="#d62728" title="command"/>
      <series x="t" y="185" style="dotted" color="#777777" title="limits"/>
      <series x="t" y="-185" style="dotted" color="#777777"/>
    </panel>
    <panel ylabel="A2 [deg]">
      <series x="t" y="q[2]*180/pi" color="black"/>
      <series x="t" y="q_ref[2]*180/pi" style="dashed" color="#d62728"/>
      <series x="t" y="3" style="dotted" color="#777777"/>
      <series x="t" y="-130" style="dotted" color="#777777"/>
    </panel>
    <panel ylabel="A3 [deg]">
      <series x="t" y="q[3]*180/pi" color="black"/>
      <series x="t" y="q_ref[3]*180/pi" style="dashed" color="#d62728"/>
      <series x="t" y="148" style="dotted" color="#777777"/>
      <series x="t" y="-120" style="dotted" color="#777777"/>
    </panel>
    <panel ylabel="A4 [deg]">
      <series x="t" y="q[4]*180/pi" color="black"/>
      <series x="t" y="q_ref[4]*180/pi" style="dashed" color="#d62728"/>
      <series x="t" y="350" style="dotted" color="#777777"/>
      <series x="t" y="-350" style="dotted" color="#777777"/>
    </panel>
    <panel ylabel="A5 [deg]">
      <series x="t" y="q[5]*180/pi" color="black"/>
      <series x="t" y="q_ref[5]*180/pi" style="dashed" color="#d62728"/>
      <series x="t" y="120" style="dotted" color="#777777"/>
      <series x="t" y="-120" style="dotted" color="#777777"/>
    </panel>
    <panel ylabel="A6 [deg]">
      <series x="t" y="q[6]*180/pi" color="black"/>
      <series x="t" y="q_ref[6]*180/pi" style="dashed" color="#d62728"/>
      <series x="t" y="350" style="dotted" color="#777777"/>
      <series x="t" y="-350" style="dotted" color="#777777"/>
    </panel>
  </figure>

  <figure id="fig_2_14_cartesian_error" number="2.14" caption="Cartesian cubic move: position-error check"
          xlabel="t [s]" ylabel="|p_ref - p| [mm]"
          note="dotted: check tolerance 0.1 mm (match = 1 below it)">
    <series x="t" y="1000*err" color="black" width="2" title="position error"/>
    <series x="t" y="0.1" style="dotted" color="#d62728" title="tolerance"/>
  </figure>
  <animation id="anim_2_7" kind="arm" fps="30" speed="0.5"/>
</diagram>
