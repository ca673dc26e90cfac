<!-- A small torso with two arms, written for sca to exercise the MJCF reader (README.md, "MJCF
     models") and loadable by MuJoCo 2.2.2 (tests/mjcf_mujoco_test.cpp compares the two):
     <include> at top level and inside a body, nested default classes, childclass, euler angles in
     the "zyx" sequence, axisangle, xyaxes, zaxis, quat, fromto on capsule / cylinder / box,
     ellipsoid, a slide joint with ref, hinges with pos and ref, several joints in one body,
     <inertial> with fullinertia and with diaginertia + quat, inertias from geoms (density, mass),
     a visual-only geom, contact exclusion. -->
<mujoco model="mjcf_torso">
  <compiler angle="degree" eulerseq="zyx" autolimits="true"/>
  <option timestep="0.002" gravity="0 0 -9.81">
    <flag filterparent="enable"/>
  </option>
  <include file="mjcf_torso_defaults.xml"/>

  <worldbody>
    <light name="top" pos="0 0 3"/>
    <geom name="floor" type="plane" size="2 2 0.1" rgba=".8 .8 .8 1"/>
    <geom name="pedestal" type="cylinder" size="0.12 0.25" pos="0 0 0.25"/>
    <body name="base" pos="0 0 0.6" childclass="robot">
      <geom name="base_box" type="box" size="0.15 0.12 0.05"/>
      <body name="torso" pos="0 0 0.05">
        <joint name="lift" type="slide" axis="0 0 1" range="0 0.3" ref="0.1"/>
        <joint name="torso_yaw" axis="0 0 1" pos="0 0.02 0.1" range="-90 90"/>
        <geom name="torso" fromto="0 0 0.15 0 0 0.42" size="0.1"/>
        <geom name="chest" type="ellipsoid" size="0.16 0.11 0.08" pos="0 0 0.4" euler="10 5 0"/>
        <body name="head" pos="0 0 0.58" euler="20 -10 5">
          <joint name="neck_pitch" axis="0 1 0" range="-30 30" ref="5"/>
          <geom name="head" type="sphere" size="0.09" pos="0 0 0.05" mass="3"/>
          <geom name="visor" type="box" size="0.02 0.08 0.02" pos="0.09 0 0.05" contype="0" conaffinity="0" group="2"/>
        </body>
        <include file="mjcf_torso_arms.xml"/>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="head" body2="upper_arm_left"/>
  </contact>

  <actuator>
    <motor name="lift" joint="lift" gear="100"/>
  </actuator>

  <keyframe>
    <!-- qpos is in radians whatever the compiler angle: lift, torso_yaw, neck_pitch, then per arm
         shoulder_pitch, shoulder_roll, elbow -->
    <key name="reach" qpos="0.2 0.5 -0.2  -1.0 0.3 0.8  -1.0 -0.3 0.8"/>
  </keyframe>
</mujoco>
