<!-- Default classes of mjcf_torso.xml (included). -->
<mujoco>
  <default>
    <geom density="800"/>
    <default class="robot">
      <geom type="capsule" size="0.05" contype="1" conaffinity="1" group="1"/>
      <joint damping="1" limited="true" range="-90 90"/>
      <default class="arm">
        <geom size="0.04" density="1100"/>
        <default class="shoulder">
          <joint range="-120 60" armature="0.01"/>
        </default>
        <default class="elbow">
          <joint axis="0 1 0" pos="0 0 0.01" range="-5 140"/>
        </default>
        <default class="forearm">
          <geom size="0.035 0.1"/>
        </default>
      </default>
    </default>
  </default>
</mujoco>
