<!--
  Bitcraze Crazyflie 2.x nano quadrotor for tacsim (MuJoCo 2.2.2 MJCF), flown under the same cascade
  as the Qball (src/vehicle/qball_controller.h: its gains are accelerations, the vehicle's mass,
  inertia, arm, thrust gain and yaw moment are read from this file).

  Body frame: the board's (x forward, y left, z up). The Crazyflie is an 'X' quad: its four motors
  sit at 45 deg between the board's axes, 46 mm from the centre, at (+-0.0325, +-0.0325) m. The
  mixer takes the layout from the rotor sites and the actuators' gear (src/vehicle/mixer.h), so the
  model is the airframe as built and yaw 0 is the board's nose along world +x. Diagonal rotors spin
  the same way: yaw reaction +0.0251 m for front-left and back-right, -0.0251 m for back-left and
  front-right, the pairing the '+'-rotated model of earlier versions had. The inertia
  is the diagonal of the principal inertias in the board's frame (the off-diagonal term, 2e-7
  kg m^2, is dropped).

  Numbers and their sources (Förster, "System identification of the Crazyflie 2.0 nano quadrocopter",
  BSc thesis, ETH Zurich 2015, as listed by Bitcraze's system-identification page and as reproduced
  in many public controllers; the thesis text itself was not read, so these are unverified copies):
  - Mass 0.027 kg; inertia Ixx 1.395e-5, Iyy 1.436e-5, Izz 2.173e-5 kg m^2; centre to rotor axis
    0.046 m (l = 92 mm between opposite motors; 0.046 / sqrt(2) = 0.0325269 m along each axis).
  - Thrust coefficient 3.1582e-10 N/rpm^2 and torque coefficient 7.9379e-12 N m/rpm^2, so the yaw
    reaction torque is 7.9379e-12 / 3.1582e-10 = 0.0251 m times the thrust.
  - Largest thrust per motor 0.15 N (as used in public Crazyflie controllers; thrust-to-weight 2.3).
    Command range 0..1, force = 0.15 N * act.
  - Motor time constant: not found in the sources above. ASSUMPTION: 0.03 s (brushed 7 mm motors
    spin up several times faster than the Qball's 0.0667 s); dyntype="filter" integrates
    act_dot = (ctrl - act)/tau explicitly: keep timestep <= 2 ms.
  - Rotor radius 0.0231 m (45 mm propellers; the value of gym-pybullet-drones' cf2x.urdf). With
    src/aero, set `aero.rotor_radius_m: 0.0231` (one rotor radius per scene).
  - Geometry (ASSUMPTION, for contacts and drawing): 30 mm board, feet at the motor pods, COM 15 mm
    above the floor at rest; a collision sphere of radius 0.07 m around the props (contype 2 like
    the Qball's cage, so two vehicles collide there).
-->
<mujoco model="crazyflie2">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" gravity="0 0 -9.81" density="0" viscosity="0"/>

  <default>
    <default class="cf_visual">
      <geom contype="0" conaffinity="0" group="1" mass="0"/>
    </default>
    <default class="cf_foot">
      <geom type="sphere" size="0.004" contype="1" conaffinity="1" group="3" mass="0" friction="1 0.005 0.0001"/>
    </default>
    <default class="cf_motor">
      <general dyntype="filter" dynprm="0.03" gaintype="fixed" gainprm="0.15" biastype="none"
               ctrllimited="true" ctrlrange="0 1"/>
    </default>
  </default>

  <asset>
    <material name="cf_board" rgba="0.1 0.3 0.15 1"/>
    <material name="cf_prop" rgba="0.2 0.2 0.2 0.6"/>
    <material name="cf_shell" rgba="0.1 0.1 0.1 0.12"/>
  </asset>

  <worldbody>
    <light name="cf_light" pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="cf_floor" type="plane" size="1 1 0.1" rgba="0.8 0.8 0.8 1"/>
    <body name="crazyflie" pos="0 0 0.015">
      <freejoint name="root"/>
      <inertial pos="0 0 0" mass="0.027" diaginertia="1.395e-5 1.436e-5 2.173e-5"/>
      <geom name="board" class="cf_visual" type="box" size="0.015 0.015 0.002" material="cf_board"/>
      <!-- The two diagonal arms of the 'X'. -->
      <geom name="arm_a" class="cf_visual" type="box" size="0.046 0.003 0.002" euler="0 0 0.7853981633974483" material="cf_board"/>
      <geom name="arm_b" class="cf_visual" type="box" size="0.046 0.003 0.002" euler="0 0 -0.7853981633974483" material="cf_board"/>
      <geom name="prop0" class="cf_visual" type="cylinder" size="0.0231 0.001" pos="0.032526911934581186 0.032526911934581186 0.01" material="cf_prop"/>
      <geom name="prop1" class="cf_visual" type="cylinder" size="0.0231 0.001" pos="-0.032526911934581186 0.032526911934581186 0.01" material="cf_prop"/>
      <geom name="prop2" class="cf_visual" type="cylinder" size="0.0231 0.001" pos="-0.032526911934581186 -0.032526911934581186 0.01" material="cf_prop"/>
      <geom name="prop3" class="cf_visual" type="cylinder" size="0.0231 0.001" pos="0.032526911934581186 -0.032526911934581186 0.01" material="cf_prop"/>
      <geom name="cage" type="sphere" size="0.07" contype="2" conaffinity="2" group="1" mass="0" material="cf_shell"/>
      <geom name="foot0" class="cf_foot" pos="0.032526911934581186 0.032526911934581186 -0.011"/>
      <geom name="foot1" class="cf_foot" pos="-0.032526911934581186 0.032526911934581186 -0.011"/>
      <geom name="foot2" class="cf_foot" pos="-0.032526911934581186 -0.032526911934581186 -0.011"/>
      <geom name="foot3" class="cf_foot" pos="0.032526911934581186 -0.032526911934581186 -0.011"/>
      <!-- Rotor sites at the motors, counter-clockwise from front-left (the order the binding
           sorts them in, by angle from +x, so log.csv's motor0..3 are motor0..3); thrust along +z. -->
      <site name="rotor0" pos="0.032526911934581186 0.032526911934581186 0.01" size="0.003"/>
      <site name="rotor1" pos="-0.032526911934581186 0.032526911934581186 0.01" size="0.003"/>
      <site name="rotor2" pos="-0.032526911934581186 -0.032526911934581186 0.01" size="0.003"/>
      <site name="rotor3" pos="0.032526911934581186 -0.032526911934581186 0.01" size="0.003"/>
      <site name="imu" pos="0 0 0" size="0.003"/>
    </body>
  </worldbody>

  <actuator>
    <!-- Diagonal rotors spin the same way; yaw reaction 0.0251 m per newton of thrust. -->
    <general name="motor0" class="cf_motor" site="rotor0" gear="0 0 1 0 0 0.0251"/>
    <general name="motor1" class="cf_motor" site="rotor1" gear="0 0 1 0 0 -0.0251"/>
    <general name="motor2" class="cf_motor" site="rotor2" gear="0 0 1 0 0 0.0251"/>
    <general name="motor3" class="cf_motor" site="rotor3" gear="0 0 1 0 0 -0.0251"/>
  </actuator>
</mujoco>
