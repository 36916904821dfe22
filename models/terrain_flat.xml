<!-- Flat road: the plane z = 0. Terrain geoms: contype 1, conaffinity 1, group 0 (the placement ray looks at group 0). -->
<mujoco model="terrain_flat">
  <worldbody>
    <geom name="road" type="plane" size="0 0 1" contype="1" conaffinity="1" group="0" friction="0.9 0.005 0.0001"
          rgba="0.35 0.35 0.35 1"/>
  </worldbody>
</mujoco>
