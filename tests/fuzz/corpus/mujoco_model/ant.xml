<!-- Kerb's Ant: a quadruped (a spherical torso and four legs, each a hip link and an ankle link),
     the robot of Gymnasium's Ant-v4, written from its physical facts. Each leg points out along a
     diagonal; a hip turns it about z (+-30 deg), an ankle lifts it about the axis across the leg
     (30 to 70 deg). Density 5. RK4 at 0.01 s. -->
<mujoco model="kerb-ant">
  <compiler angle="degree" coordinate="local" inertiafromgeom="true"/>
  <option timestep="0.01" integrator="RK4"/>

  <default>
    <joint limited="true" armature="1" damping="1"/>
    <!-- the floor takes these defaults too: friction 1, margin 0.01 -->
    <geom contype="1" conaffinity="0" condim="3" density="5.0" friction="1 0.5 0.5" margin="0.01"
          rgba="0.85 0.55 0.3 1"/>
  </default>

  <asset>
    <texture type="skybox" builtin="gradient" width="64" height="64" rgb1="0.65 0.75 0.85" rgb2="0.2 0.25 0.3"/>
    <texture name="grid" type="2d" builtin="checker" width="64" height="64" rgb1="0.25 0.3 0.35" rgb2="0.45 0.5 0.55"/>
    <material name="ground" texture="grid" texrepeat="60 60"/>
  </asset>

  <worldbody>
    <light directional="true" pos="0 0 1.3" dir="0 0 -1.3" diffuse="1 1 1" specular="0.1 0.1 0.1"/>
    <geom name="floor" type="plane" pos="0 0 0" size="40 40 40" conaffinity="1" condim="3" material="ground" rgba="1 1 1 1"/>

    <body name="torso" pos="0 0 0.75">
      <camera name="side" mode="trackcom" pos="0 -3 0.3" xyaxes="1 0 0 0 0 1"/>
      <geom name="torso" type="sphere" pos="0 0 0" size="0.25"/>
      <joint name="root" type="free" pos="0 0 0" limited="false" armature="0" damping="0" margin="0.01"/>

      <!-- leg 1: front left (+x, +y) -->
      <body name="front_left_leg" pos="0 0 0">
        <geom name="hip_link_1" type="capsule" fromto="0 0 0 0.2 0.2 0" size="0.08"/>
        <body name="front_left_hip" pos="0.2 0.2 0">
          <joint name="hip_1" type="hinge" pos="0 0 0" axis="0 0 1" range="-30 30"/>
          <geom name="thigh_1" type="capsule" fromto="0 0 0 0.2 0.2 0" size="0.08"/>
          <body name="front_left_foot" pos="0.2 0.2 0">
            <joint name="ankle_1" type="hinge" pos="0 0 0" axis="-1 1 0" range="30 70"/>
            <geom name="foot_1" type="capsule" fromto="0 0 0 0.4 0.4 0" size="0.08"/>
          </body>
        </body>
      </body>

      <!-- leg 2: front right (-x, +y) -->
      <body name="front_right_leg" pos="0 0 0">
        <geom name="hip_link_2" type="capsule" fromto="0 0 0 -0.2 0.2 0" size="0.08"/>
        <body name="front_right_hip" pos="-0.2 0.2 0">
          <joint name="hip_2" type="hinge" pos="0 0 0" axis="0 0 1" range="-30 30"/>
          <geom name="thigh_2" type="capsule" fromto="0 0 0 -0.2 0.2 0" size="0.08"/>
          <body name="front_right_foot" pos="-0.2 0.2 0">
            <joint name="ankle_2" type="hinge" pos="0 0 0" axis="1 1 0" range="-70 -30"/>
            <geom name="foot_2" type="capsule" fromto="0 0 0 -0.4 0.4 0" size="0.08"/>
          </body>
        </body>
      </body>

      <!-- leg 3: back left (-x, -y) -->
      <body name="back_left_leg" pos="0 0 0">
        <geom name="hip_link_3" type="capsule" fromto="0 0 0 -0.2 -0.2 0" size="0.08"/>
        <body name="back_left_hip" pos="-0.2 -0.2 0">
          <joint name="hip_3" type="hinge" pos="0 0 0" axis="0 0 1" range="-30 30"/>
          <geom name="thigh_3" type="capsule" fromto="0 0 0 -0.2 -0.2 0" size="0.08"/>
          <body name="back_left_foot" pos="-0.2 -0.2 0">
            <joint name="ankle_3" type="hinge" pos="0 0 0" axis="-1 1 0" range="-70 -30"/>
            <geom name="foot_3" type="capsule" fromto="0 0 0 -0.4 -0.4 0" size="0.08"/>
          </body>
        </body>
      </body>

      <!-- leg 4: back right (+x, -y) -->
      <body name="back_right_leg" pos="0 0 0">
        <geom name="hip_link_4" type="capsule" fromto="0 0 0 0.2 -0.2 0" size="0.08"/>
        <body name="back_right_hip" pos="0.2 -0.2 0">
          <joint name="hip_4" type="hinge" pos="0 0 0" axis="0 0 1" range="-30 30"/>
          <geom name="thigh_4" type="capsule" fromto="0 0 0 0.2 -0.2 0" size="0.08"/>
          <body name="back_right_foot" pos="0.2 -0.2 0">
            <joint name="ankle_4" type="hinge" pos="0 0 0" axis="1 1 0" range="30 70"/>
            <geom name="foot_4" type="capsule" fromto="0 0 0 0.4 -0.4 0" size="0.08"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- Gymnasium's action order: leg 4 first, then legs 1, 2, 3; hip before ankle -->
  <actuator>
    <motor joint="hip_4" gear="150" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="ankle_4" gear="150" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="hip_1" gear="150" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="ankle_1" gear="150" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="hip_2" gear="150" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="ankle_2" gear="150" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="hip_3" gear="150" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="ankle_3" gear="150" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
