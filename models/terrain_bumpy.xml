<!-- Undulating road: the plane z = 0 with a roughness made of plane waves with wavelengths 4-32 m whose wave
     vectors point in many directions, so the left and right wheels see different heights (roll and pitch
     excitation); RMS 0.025 m. The waves form a periodic 64 m tile (sim/mujoco_terrain.h) that sim/rough_road.h
     lays out turned and shifted so that the road does not repeat. The roughness exists for the tyres only
     (sim/road_surface.h); MuJoCo shows the plane. The mocap body terrain_tile carries the roughness' origin: the
     drive's seed places it. -->
<mujoco model="terrain_bumpy">
  <custom>
    <text name="vfe_road_roughness" data="bumpy"/>
  </custom>
  <worldbody>
    <geom name="road" type="plane" size="0 0 1" contype="1" conaffinity="1" group="0" friction="0.9 0.005 0.0001"
          rgba="0.35 0.35 0.35 1"/>
    <body name="terrain_tile" mocap="true" pos="0 0 0"/>
  </worldbody>
</mujoco>
