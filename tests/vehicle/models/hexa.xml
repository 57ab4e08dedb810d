<!--
  A test hexacopter (not a real vehicle): 2 kg, diagonal inertia 0.05 0.05 0.09 kg m^2, six rotors
  every 60 deg from body +x at 0.25 m, thrust 100 N per unit command (ctrlrange 0..0.08: 8 N per
  rotor, thrust-to-weight 2.4), yaw reaction 0.02 m per newton alternating -, +, -, +, -, + (rotor
  0 at +x reacts clockwise), motor lag 0.05 s. Used by tests/vehicle/allocation_test.cc (its
  allocation matrix by hand) and tests/sim/airframe_flight_test.cc (a hover through the runner).
-->
<mujoco model="hexa">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" gravity="0 0 -9.81" density="0" viscosity="0"/>
  <default>
    <default class="hx_visual">
      <geom contype="0" conaffinity="0" group="1" mass="0"/>
    </default>
    <default class="hx_foot">
      <geom type="sphere" size="0.012" contype="1" conaffinity="1" group="3" mass="0" friction="1 0.005 0.0001"/>
    </default>
    <default class="hx_motor">
      <general dyntype="filter" dynprm="0.05" gaintype="fixed" gainprm="100" biastype="none"
               ctrllimited="true" ctrlrange="0 0.08"/>
    </default>
  </default>
  <worldbody>
    <geom name="hx_floor" type="plane" size="3 3 0.1"/>
    <body name="hexa" pos="0 0 0.09">
      <freejoint name="root"/>
      <inertial pos="0 0 0" mass="2" diaginertia="0.05 0.05 0.09"/>
      <geom name="hub" class="hx_visual" type="cylinder" size="0.06 0.03"/>
      <geom name="prop0" class="hx_visual" type="cylinder" size="0.1 0.002" pos="0.25 0 0.03"/>
      <geom name="prop1" class="hx_visual" type="cylinder" size="0.1 0.002" pos="0.125 0.21650635094610965 0.03"/>
      <geom name="prop2" class="hx_visual" type="cylinder" size="0.1 0.002" pos="-0.125 0.21650635094610965 0.03"/>
      <geom name="prop3" class="hx_visual" type="cylinder" size="0.1 0.002" pos="-0.25 0 0.03"/>
      <geom name="prop4" class="hx_visual" type="cylinder" size="0.1 0.002" pos="-0.125 -0.21650635094610965 0.03"/>
      <geom name="prop5" class="hx_visual" type="cylinder" size="0.1 0.002" pos="0.125 -0.21650635094610965 0.03"/>
      <geom name="cage" type="sphere" size="0.4" contype="2" conaffinity="2" group="1" mass="0"/>
      <geom name="foot0" class="hx_foot" pos="0.15 0 -0.078"/>
      <geom name="foot1" class="hx_foot" pos="-0.075 0.13 -0.078"/>
      <geom name="foot2" class="hx_foot" pos="-0.075 -0.13 -0.078"/>
      <site name="rotor0" pos="0.25 0 0.03" size="0.01"/>
      <site name="rotor1" pos="0.125 0.21650635094610965 0.03" size="0.01"/>
      <site name="rotor2" pos="-0.125 0.21650635094610965 0.03" size="0.01"/>
      <site name="rotor3" pos="-0.25 0 0.03" size="0.01"/>
      <site name="rotor4" pos="-0.125 -0.21650635094610965 0.03" size="0.01"/>
      <site name="rotor5" pos="0.125 -0.21650635094610965 0.03" size="0.01"/>
      <site name="imu" pos="0 0 0" size="0.01"/>
    </body>
  </worldbody>
  <actuator>
    <general name="motor0" class="hx_motor" site="rotor0" gear="0 0 1 0 0 -0.02"/>
    <general name="motor1" class="hx_motor" site="rotor1" gear="0 0 1 0 0 0.02"/>
    <general name="motor2" class="hx_motor" site="rotor2" gear="0 0 1 0 0 -0.02"/>
    <general name="motor3" class="hx_motor" site="rotor3" gear="0 0 1 0 0 0.02"/>
    <general name="motor4" class="hx_motor" site="rotor4" gear="0 0 1 0 0 -0.02"/>
    <general name="motor5" class="hx_motor" site="rotor5" gear="0 0 1 0 0 0.02"/>
  </actuator>
</mujoco>
