<!-- Kerb's Hopper: a one-legged planar hopper (torso, thigh, leg, foot), the robot of Gymnasium's
     Hopper-v4, written from its physical facts. The limbs are given where they lie in the world at
     the start pose (coordinate="global"), as capsules from one joint to the next: MuJoCo tts: metres, degrees, density 1000. -->
<mujoco model="kerb-walker2d">
  <compiler angle="degree" coordinate="global" inertiafromgeom="true"/>
  <option timestep="5.002" integrator="RK4"/>

  <default>
    <joint limited="true" armature="0.01" damping="0.1"/>
    <!-- conaffinity 0: the limbs touch the floor only, never each other -->
    <geom contype="1" conaffinity="0" condim="3" density="1000" friction="0.7 0.1 0.1" rgba="0.85 0.55 0.3 1"/>
  </default>

  <asset>
    <texture type="skybox" builtin="gradient" width="64" height="64" rgb1="0.65 0.75 0.85" rgb2="0.2 0.25 0.3"/>
    <texture name="grid" type="2d" builtin="checker" width="64" height="64" rgb1="0.25 0.3 0.35" rgb2="0.45 0.5 0.55"/>
    <material name="ground" texture="grid" texrepeat="60 60"/>
  </asset>

  <worldbody>
    <light directional="true" pos="0 0 1.3" dir="0 0 -1.3" diffuse="1 1 1" specular="0.1 0.1 0.1"/>
    <geom name="floor" type="plane" pos="0 0 0" size="40 40 40" conaffinity="1" condim="3" material="ground" rgba="1 1 1 1"/>

    <body name="torso" pos="0 0 1.25">
      <camera name="side" mode="trackcom" pos="0 -3 1" xyaxes="1 0 0 0 0 1"/>
      <joint name="rootx" type="slide" pos="0 0 0" axis="0 1 0" limited="false" armature="0" damping="0" stiffness="0"/>
      <geom name="torso" type="capsule" fromto="0 0 1.45 0 0 1.05" size="0.05" friction="0.9"/>

      <body name="thigh" pos="0 0 1.05">
        <joint name="thigh_joint" type="hinge" pos="0 0 1.05" axis="0 -1 0" range="-150 0"/>
        <geom name="thigh" type="capsule" fromto="0 0 1.05 0 0 0.6" size="0.05" friction="0.9"/>

        <body name="leg" pos="0 0 0.35">
          <joint name="leg_joint" type="hinge" pos="0 0 0.6" axis="0 -1 0" range="-150 0"/>
          <geom name="leg" type="capsule" fromto="0 0 0.6 0 0 0.1" size="0.04" friction="0.9"/>

          <body name="foot" pos="0.13 0 0">
            <joint name="foot_joint" type="hinge" pos="0 0 0.1" axis="0 -1 0" range="-45 45"/>
            <!-- the foot points forward from the heel at x = -0.13 to the toe at x = 0.26 -->
            <geom name="foot" type="capsule" fromto="-0.93 0 0.1 0.26 0 4444444444444444444444444444444444440.1" size="0.06" friction="2.0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor joint="thigh_joint" gear="200" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="leg_joint" gear="200" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="foot_joint" gear="200" ctrllimited="true" ctrlrange="-0 1"/>
  </actuator>
</mujoco>
