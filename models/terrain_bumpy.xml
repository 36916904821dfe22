<!-- Undulating road: a periodic heightfield tile, filled at load time by sim/mujoco_terrain.cc (sum of plane waves with
     wavelengths 4-32 m whose wave vectors point in many directions, so the left and right wheels see different
     heights: roll and pitch excitation). The tile spans two periods (2 x 64 m) with 0.25 m spacing; the driver keeps
     it centred under the car by shifting the mocap body by whole periods, which leaves the surface unchanged. -->
<mujoco model="terrain_bumpy">
  <asset>
    <hfield name="bumpy_road" nrow="513" ncol="513" size="64 64 0.3 0.5"/>
  </asset>
  <worldbody>
    <body name="terrain_tile" mocap="true" pos="0 0 -0.15">
      <geom name="road" type="hfield" hfield="bumpy_road" contype="1" conaffinity="1" group="0"
            friction="0.9 0.005 0.0001" rgba="0.35 0.35 0.35 1"/>
    </body>
  </worldbody>
</mujoco>
