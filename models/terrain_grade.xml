<!-- Constant grade: a plane with a 6 % slope (atan 0.06 = 0.05993 rad), uphill towards +x (rotation about y). -->
<mujoco model="terrain_grade">
  <compiler angle="radian"/>
  <worldbody>
    <geom name="road" type="plane" size="0 0 1" euler="0 -0.0599282 0" contype="1" conaffinity="1" group="0"
          friction="0.9 0.005 0.0001" rgba="0.35 0.35 0.35 1"/>
  </worldbody>
</mujoco>
