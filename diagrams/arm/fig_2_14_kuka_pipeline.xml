<?xml version="1.0"?>
<!-- Doc B Fig. 2.14 (SPEC 4.14, 8.5): the control pipeline of the KUKA KR C 125/2, closed in
     simulation. Teach pendant (two taught joint configurations) -> [software, dashed in the
     figure: forward kinematics -> Cartesian point storage -> trajectory planner (cubic K-13 per
     Cartesian coordinate, Doc B section 2.7, EK-18) -> inverse kinematics] -> [drives: motor
     driver (joint position loop per axis, Pid) -> motor dynamics (JointMotor, SPEC 8.6 speed
     limits as saturation)] -> physical position (forward kinematics of the actual joints) ->
     position-error check against the planned position.
     Proposals: the planner holds the start orientation (SPEC P-10: Doc B plans positions
     only); the drives are ideal rate sources behind a P position loop (Doc B gives no drive
     data); the robot dynamics of Fig. 2.14 is not modelled (rigid arm, joints follow the
     motors). The experiment files include this file and set the parameters. -->
<diagram figure="2.14" title="KUKA KR C 125/2 control pipeline" t_end="5" solver="cvode-bdf"
         rtol="1e-8" atol="1e-10" output_step="0.01">
  <!-- PROVISIONAL DH table of the KUKA (I)R 125 (SPEC 8.6: FreeCAD Robot Workbench kr_125.csv,
       a secondary source; Doc B gives no DH parameters and it is not established that this is
       the KR 125/2 variant). One row per axis: a [m], alpha [deg], d [m], theta_off [deg],
       rotation direction, A min [deg], A max [deg]; theta_i = direction A_i + theta_off_i. -->
  <param name="dh" value="[0.410 -90  0.865    0 -1 -185 185;
                           1.000   0  0        0  1 -130   3;
                           0.045  90  0      -90  1 -120 148;
                           0     -90 -1.000    0  1 -350 350;
                           0      90  0        0  1 -120 120;
                           0     180 -0.210  180  1 -350 350]"/>
  <param name="joints" type="string" value="RRRRRR"/>
  <!-- SPEC 8.6 axis speeds [deg/s] (provisional, like the table) -->
  <param name="v_max" value="[100 100 100 154 167 251]"/>
  <!-- teach pendant: the two taught configurations, axis values A_1..A_6 [deg] -->
  <param name="q_start" value="[-20 -80 100 0 40 0]"/>
  <param name="q_end" value="[25 -60 70 10 50 -10]"/>
  <param name="t0" value="0.5"/>        <!-- start of the move [s] -->
  <param name="tf" value="3"/>          <!-- move time [s] -->
  <param name="period" value="0.001"/>  <!-- software (IK) sample period [s] -->
  <param name="kp" value="50"/>         <!-- position-loop gain = loop bandwidth [1/s] -->
  <param name="tol" value="1e-4"/>      <!-- position-error check tolerance [m] -->

  <!-- The software part (dashed in Fig. 2.14): FK of the taught configurations and point
       storage (one block), planner, inverse kinematics. -->
  <subsystem id="software">
    <block id="storage" type="CartesianPointStorage" dh="dh" joints="${joints}" angles="deg"
           q_start="q_start" q_end="q_end"/>
    <block id="planner" type="CubicTrajectory" ports="q0 qf" tf="tf" t0="t0"/>
    <block id="ik" type="InverseKinematics" dh="dh" joints="${joints}" angles="deg" q0="q_start"
           period="period"/>
    <connect from="storage.p_start" to="planner.q0"/>
    <connect from="storage.p_end" to="planner.qf"/>
    <connect from="planner.q" to="ik.p"/>
    <connect from="storage.R_start" to="ik.R"/>   <!-- orientation held: SPEC P-10 -->
    <outport name="q_ref" from="ik.q"/>
    <outport name="p_ref" from="planner.q"/>
    <outport name="v_ref" from="planner.qd"/>
    <outport name="status" from="ik.status"/>
  </subsystem>

  <!-- The drives ("operate", fig_2_14_drives.xml): per axis e = q_ref - q, u = Kp e,
       q' = sat(u, v_max). -->
  <subsystem id="drives" file="fig_2_14_drives.xml" kp="kp" v_max="v_max" q_start="q_start"/>

  <!-- Physical position: forward kinematics of the actual joints; the position-error check. -->
  <block id="fk" type="DhChain" dh="dh" joints="${joints}" angles="deg"/>
  <block id="check" type="PositionErrorCheck" tol="tol"/>
  <connect from="software.q_ref" to="drives.q_ref"/>
  <connect from="drives.q" to="fk.q"/>
  <connect from="software.p_ref" to="check.p_ref"/>
  <connect from="fk.p" to="check.p"/>
  <outport name="q" from="drives.q"/>
  <outport name="q_ref" from="software.q_ref"/>
  <outport name="p" from="fk.p"/>
  <outport name="p_ref" from="software.p_ref"/>
  <outport name="err" from="check.err"/>
</diagram>
