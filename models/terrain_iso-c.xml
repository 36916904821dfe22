<!-- ISO 8608 class C road: random roughness (sim/iso8608_road.h) on the plane z = 0. The roughness (a periodic
     64 m tile generated at load time, laid out so that it does not repeat: sim/rough_road.h) exists for the tyres
     only (sim/road_surface.h); MuJoCo shows the plane. The mocap body terrain_tile carries the roughness' origin:
     the drive's seed places it. -->
<mujoco model="terrain_iso-c">
  <custom>
    <text name="vfe_road_roughness" data="iso8608 C"/>
  </custom>
  <worldbody>
    <geom name="road" type="plane" size="0 0 1" contype="1" conaffinity="1" group="0" rgba="0.35 0.35 0.35 1"/>
    <body name="terrain_tile" mocap="true" pos="0 0 0"/>
  </worldbody>
</mujoco>
