<!-- vfe reference passenger car (design calculation: models/README.md).
     Units SI, angles in radians. Chassis origin: below the rear-axle centre by the unloaded tyre radius;
     the site vehicle_frame marks V at Vo, the rear-axle centre at road height at static ride height (one static
     tyre deflection above the chassis origin); axes x forward, y left, z up (ISO 8855, CONVENTIONS.md).
     Spliced with a terrain file by sim/mujoco_model_cache.cc; loadable on its own for inspection. -->
<mujoco model="car">
  <compiler angle="radian"/>
  <custom>
    <!-- Read by sim/vehicle_params.cc: the driver and the placement need the geometry and the limits. -->
    <numeric name="vfe_wheelbase_m" data="2.71"/>
    <numeric name="vfe_track_m" data="1.60"/>
    <numeric name="vfe_wheel_radius_m" data="0.316"/>
    <numeric name="vfe_max_steer_rad" data="0.60"/>
    <numeric name="vfe_max_steer_rate_radps" data="1.0"/>
    <numeric name="vfe_max_drive_torque_nm" data="2500"/>
    <numeric name="vfe_drive_front_fraction" data="1.0"/>
    <numeric name="vfe_max_brake_torque_nm" data="5000"/>
    <numeric name="vfe_brake_front_fraction" data="0.65"/>
    <numeric name="vfe_mass_kg" data="1600"/>
    <!-- aerodynamic drag area C_d A, m^2: C_d 0.30 x frontal area 2.17 m^2 (a mid-size saloon) -->
    <numeric name="vfe_drag_area_m2" data="0.65"/>
    <!-- Tyre (sim/pacejka_tyre.h, sources in models/README.md) -->
    <numeric name="vfe_tyre_nominal_load_n" data="4000"/>
    <numeric name="vfe_tyre_pky1" data="21.0"/>
    <numeric name="vfe_tyre_pky2" data="2.0"/>
    <numeric name="vfe_tyre_pcy1" data="1.3"/>
    <numeric name="vfe_tyre_pdy1" data="1.1"/>
    <numeric name="vfe_tyre_pdy2" data="-0.1"/>
    <numeric name="vfe_tyre_pey1" data="-1.5"/>
    <numeric name="vfe_tyre_pkx1" data="20.0"/>
    <numeric name="vfe_tyre_pcx1" data="1.65"/>
    <numeric name="vfe_tyre_pdx1" data="1.05"/>
    <numeric name="vfe_tyre_pdx2" data="-0.08"/>
    <numeric name="vfe_tyre_pex1" data="0.0"/>
    <numeric name="vfe_tyre_rbx1" data="12.35"/>
    <numeric name="vfe_tyre_rbx2" data="10.77"/>
    <numeric name="vfe_tyre_rby1" data="10.62"/>
    <numeric name="vfe_tyre_rby2" data="7.82"/>
    <numeric name="vfe_tyre_trail0_m" data="0.03"/>
    <numeric name="vfe_tyre_trail_b" data="10.0"/>
    <numeric name="vfe_tyre_relaxation_length_x_m" data="0.3"/>
    <numeric name="vfe_tyre_relaxation_length_y_m" data="0.45"/>
    <numeric name="vfe_tyre_low_speed_damping_x_nspm" data="1500"/>
    <numeric name="vfe_tyre_low_speed_damping_y_nspm" data="6000"/>
    <numeric name="vfe_tyre_low_speed_blend_mps" data="2.0"/>
    <numeric name="vfe_tyre_rolling_resistance" data="0.010"/>
    <numeric name="vfe_tyre_rolling_resistance_per_mps" data="2.2e-4"/>
    <numeric name="vfe_tyre_unloaded_radius_m" data="0.316"/>
    <numeric name="vfe_tyre_vertical_stiffness_npm" data="230000"/>
    <numeric name="vfe_tyre_vertical_damping_nspm" data="300"/>
    <!-- Suspension kinematics (sim/suspension_geometry.h) -->
    <numeric name="vfe_roll_centre_height_front_m" data="0.08"/>
    <numeric name="vfe_roll_centre_height_rear_m" data="0.15"/>
    <numeric name="vfe_anti_dive_front" data="0.4"/>
    <numeric name="vfe_anti_squat_rear" data="0.5"/>
    <numeric name="vfe_cg_height_m" data="0.55"/>
  </custom>
  <default>
    <default class="car">
      <geom contype="0" conaffinity="0" group="2" rgba="0.2 0.35 0.7 1"/>
      <default class="car_tyre">
        <!-- Visual only: the tyre forces come from sim/tyre_forces.cc (Magic Formula, radial stiffness),
             so the wheel geoms collide with nothing (contype = conaffinity = 0). -->
        <geom type="sphere" size="0.316" contype="0" conaffinity="0" group="1"
              rgba="0.1 0.1 0.1 1"/>
      </default>
      <default class="car_front_susp">
        <joint type="slide" axis="0 0 1" limited="true" range="-0.12 0.10"
               stiffness="24104" springref="-0.17256" damping="1918" armature="0"/>
      </default>
      <default class="car_rear_susp">
        <joint type="slide" axis="0 0 1" limited="true" range="-0.12 0.10"
               stiffness="16827" springref="-0.17256" damping="1339" armature="0"/>
      </default>
      <default class="car_steer">
        <joint type="hinge" axis="0 0 1" limited="true" range="-0.65 0.65" damping="150"/>
      </default>
      <default class="car_spin">
        <joint type="hinge" axis="0 1 0" damping="0.01"/>
      </default>
    </default>
  </default>
  <worldbody>
    <body name="chassis" childclass="car" pos="0 0 0">
      <joint name="chassis_free" type="free" limited="false" damping="0" stiffness="0"/>
      <!-- Sprung mass 1440 kg at 1.596 m ahead of the rear axle (whole car 58 % front), 0.578 m above the road. -->
      <inertial pos="1.596 0 0.592" mass="1440" diaginertia="500 2560 2750"/>
      <!-- Vo at road height at static ride height: the rear tyres deflect 3296 N / 230 kN/m = 14.3 mm. -->
      <site name="vehicle_frame" pos="0 0 0.0143" size="0.05" rgba="1 0 0 1"/>
      <geom name="body_shell" type="box" pos="1.35 0 0.75" size="2.2 0.85 0.35" mass="0" rgba="0.2 0.35 0.7 0.4"/>
      <!-- Front left -->
      <body name="fl_upright" pos="2.71 0.80 0.3105">
        <joint name="fl_susp" class="car_front_susp"/>
        <inertial pos="0 0 0" mass="20" diaginertia="0.4 0.4 0.4"/>
        <body name="fl_knuckle">
          <joint name="fl_steer" class="car_steer"/>
          <inertial pos="0 0 0" mass="5" diaginertia="0.05 0.05 0.05"/>
          <body name="fl_wheel">
            <joint name="fl_spin" class="car_spin"/>
            <inertial pos="0 0 0" mass="15" diaginertia="0.7 1.1 0.7"/>
            <geom name="fl_tyre" class="car_tyre" />
          </body>
        </body>
      </body>
      <!-- Front right -->
      <body name="fr_upright" pos="2.71 -0.80 0.3105">
        <joint name="fr_susp" class="car_front_susp"/>
        <inertial pos="0 0 0" mass="20" diaginertia="0.4 0.4 0.4"/>
        <body name="fr_knuckle">
          <joint name="fr_steer" class="car_steer"/>
          <inertial pos="0 0 0" mass="5" diaginertia="0.05 0.05 0.05"/>
          <body name="fr_wheel">
            <joint name="fr_spin" class="car_spin"/>
            <inertial pos="0 0 0" mass="15" diaginertia="0.7 1.1 0.7"/>
            <geom name="fr_tyre" class="car_tyre" />
          </body>
        </body>
      </body>
      <!-- Rear left -->
      <body name="rl_upright" pos="0 0.80 0.316">
        <joint name="rl_susp" class="car_rear_susp"/>
        <inertial pos="0 0 0" mass="25" diaginertia="0.45 0.45 0.45"/>
        <body name="rl_wheel">
          <joint name="rl_spin" class="car_spin"/>
          <inertial pos="0 0 0" mass="15" diaginertia="0.7 1.1 0.7"/>
          <geom name="rl_tyre" class="car_tyre" />
        </body>
      </body>
      <!-- Rear right -->
      <body name="rr_upright" pos="0 -0.80 0.316">
        <joint name="rr_susp" class="car_rear_susp"/>
        <inertial pos="0 0 0" mass="25" diaginertia="0.45 0.45 0.45"/>
        <body name="rr_wheel">
          <joint name="rr_spin" class="car_spin"/>
          <inertial pos="0 0 0" mass="15" diaginertia="0.7 1.1 0.7"/>
          <geom name="rr_tyre" class="car_tyre" />
        </body>
      </body>
    </body>
  </worldbody>
  <tendon>
    <!-- Anti-roll bars: a spring on the left-right difference of the suspension travel (roll stiffness k t^2). -->
    <fixed name="arb_front" stiffness="10686">
      <joint joint="fl_susp" coef="1"/>
      <joint joint="fr_susp" coef="-1"/>
    </fixed>
    <fixed name="arb_rear" stiffness="7124">
      <joint joint="rl_susp" coef="1"/>
      <joint joint="rr_susp" coef="-1"/>
    </fixed>
  </tendon>
  <actuator>
    <!-- Wheel torque (drive and brake, computed by sim/driver.cc); steering angle servos (Ackermann in the driver). -->
    <motor name="fl_torque" joint="fl_spin" ctrllimited="true" ctrlrange="-2500 2500"/>
    <motor name="fr_torque" joint="fr_spin" ctrllimited="true" ctrlrange="-2500 2500"/>
    <motor name="rl_torque" joint="rl_spin" ctrllimited="true" ctrlrange="-2500 2500"/>
    <motor name="rr_torque" joint="rr_spin" ctrllimited="true" ctrlrange="-2500 2500"/>
    <position name="fl_steer_servo" joint="fl_steer" kp="3000" ctrllimited="true" ctrlrange="-0.65 0.65"/>
    <position name="fr_steer_servo" joint="fr_steer" kp="3000" ctrllimited="true" ctrlrange="-0.65 0.65"/>
  </actuator>
</mujoco>
