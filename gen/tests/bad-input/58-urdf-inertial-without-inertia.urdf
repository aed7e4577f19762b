<?xml version="1.0"?>
<!-- expect: the `<inertial>` of link `a` has no `<inertia>` @ 6:5 -->
<robot name="bad">
  <link name="base"/>
  <link name="a">
    <inertial>
      <mass value="1.0"/>
    </inertial>
  </link>
  <joint name="j1" type="continuous">
    <parent link="base"/>
    <child link="a"/>
  </joint>
</robot>
