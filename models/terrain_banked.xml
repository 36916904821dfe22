<!-- Banked road: a plane with 4 degrees (0.0698 rad) of cross-slope, rising towards +y (rotation about x).
     Driving along +x the car leans right (roll about x is negative); along -x it leans left. -->
<mujoco model="terrain_banked">
  <compiler angle="radian"/>
  <worldbody>
    <geom name="road" type="plane" size="0 0 1" euler="0.0698132 0 0" contype="1" conaffinity="1" group="0"
          friction="0.9 0.005 0.0001" rgba="0.35 0.35 0.35 1"/>
  </worldbody>
</mujoco>
