<!-- ISO 8608 class D road: random roughness (sim/iso8608_road.h) on the plane z = 0. The roughness is a periodic
     64 m tile generated at load time; it exists for the tyres only (sim/road_surface.h), MuJoCo shows the plane.
     The mocap body terrain_tile carries the tile's origin: the drive's seed places it, as for the bumpy road. -->
<mujoco model="terrain_iso-d">
  <custom>
    <text name="vfe_road_iso8608_class" data="D"/>
  </custom>
  <worldbody>
    <geom name="road" type="plane" size="0 0 1" contype="1" conaffinity="1" group="0" rgba="0.35 0.35 0.35 1"/>
    <body name="terrain_tile" mocap="true" pos="0 0 0"/>
  </worldbody>
</mujoco>
