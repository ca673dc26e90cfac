<!-- The two arms of mjcf_torso.xml (included inside the torso body). -->
<mujoco>
  <body name="upper_arm_left" pos="0 0.2 0.38" xyaxes="0 1 0 -1 0.1 0" childclass="arm">
    <joint name="shoulder_pitch_left" class="shoulder" axis="0 1 0" pos="0 0 0.02"/>
    <joint name="shoulder_roll_left" class="shoulder" axis="1 0 0.2" pos="0 0.01 0"/>
    <geom name="upper_arm_left" fromto="0 0 0 0 0 -0.28"/>
    <body name="forearm_left" pos="0 0 -0.3" axisangle="1 0 0 15">
      <joint name="elbow_left" class="elbow" ref="20"/>
      <geom name="forearm_left" class="forearm" fromto="0 0 0 0.02 0 -0.25"/>
      <body name="hand_left" pos="0 0 -0.28" quat="0.9 0.1 0.2 0.3">
        <geom name="hand_left" type="box" size="0.04 0.03 0.06"/>
        <geom name="palm_left" type="box" fromto="0 0 0 0 0.01 -0.05" size="0.02"/>
      </body>
    </body>
  </body>
  <body name="upper_arm_right" pos="0 -0.2 0.38" zaxis="0 0.3 1" childclass="arm">
    <joint name="shoulder_pitch_right" class="shoulder" axis="0 1 0" pos="0 0 0.02"/>
    <joint name="shoulder_roll_right" class="shoulder" axis="-1 0 0.2" pos="0 -0.01 0"/>
    <geom name="upper_arm_right" type="cylinder" fromto="0 0 0 0 0 -0.28" size="0.045"/>
    <body name="forearm_right" pos="0 0 -0.3" euler="0 -15 30">
      <joint name="elbow_right" class="elbow" ref="20"/>
      <inertial pos="0.01 0 -0.12" quat="0.98 0.1 0 0.17" mass="1.2" diaginertia="0.012 0.011 0.002"/>
      <geom name="forearm_right" class="forearm" fromto="0 0 0 -0.02 0 -0.25"/>
      <body name="hand_right" pos="0 0 -0.28">
        <inertial pos="0 0 -0.03" mass="0.4" fullinertia="0.0006 0.0005 0.0003 0.00002 -0.00001 0.00003"/>
        <geom name="hand_right" type="ellipsoid" size="0.035 0.05 0.07" pos="0 0 -0.03" axisangle="0 0 1 30"/>
      </body>
    </body>
  </body>
</mujoco>
