<!-- A small hand-written humanoid for the render tests (11 joints, names and layout as the MJCF
     humanoid generator makes them: one body per skeleton joint, identity rest orientation, free
     root, ball joints). Kept separate from humanoid_models/ so that golden images do not change
     when the generated humanoids do. tests/render/render_test_util.h has the matching skeleton. -->
<mujoco model="stick">
  <compiler angle="radian" inertiafromgeom="true"/>
  <visual>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="2048"/>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.4 0.4 0.4" specular="0.1 0.1 0.1"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.35 0.37 0.40" rgb2="0.45 0.47 0.50"
             width="256" height="256"/>
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0.1"/>
  </asset>
  <default>
    <geom rgba="0.85 0.80 0.75 1" density="1000"/>
  </default>
  <worldbody>
    <light name="sun" pos="1 -1 5" dir="-0.2 0.2 -1" directional="true" diffuse="0.7 0.7 0.7"
           specular="0.2 0.2 0.2" castshadow="true"/>
    <geom name="floor" type="plane" size="10 10 0.1" material="grid"/>
    <camera name="side" pos="0 -4 1.2" xyaxes="1 0 0 0 0.25 1"/>
    <body name="obstacle" pos="1.2 0.9 0.3">
      <geom name="obstacle" type="box" size="0.3 0.3 0.3" rgba="0.4 0.25 0.15 1"/>
    </body>
    <body name="pelvis" pos="0 0 0.95">
      <freejoint name="pelvis"/>
      <geom type="capsule" fromto="0 -0.1 0 0 0.1 0" size="0.07"/>
      <body name="spine" pos="0 0 0.1">
        <joint name="spine" type="ball"/>
        <geom type="capsule" fromto="0 0 0 0 0 0.4" size="0.08"/>
        <body name="head" pos="0 0 0.5">
          <joint name="head" type="ball"/>
          <geom type="sphere" pos="0 0 0.08" size="0.1"/>
          <geom type="box" pos="0.09 0 0.08" size="0.03 0.04 0.02" rgba="0.2 0.2 0.2 1"/>
        </body>
        <body name="l_shoulder" pos="0 0.2 0.4">
          <joint name="l_shoulder" type="ball"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.28" size="0.045"/>
          <body name="l_elbow" pos="0 0 -0.28">
            <joint name="l_elbow" type="ball"/>
            <geom type="capsule" fromto="0 0 0 0 0 -0.26" size="0.04"/>
          </body>
        </body>
        <body name="r_shoulder" pos="0 -0.2 0.4">
          <joint name="r_shoulder" type="ball"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.28" size="0.045"/>
          <body name="r_elbow" pos="0 0 -0.28">
            <joint name="r_elbow" type="ball"/>
            <geom type="capsule" fromto="0 0 0 0 0 -0.26" size="0.04"/>
          </body>
        </body>
      </body>
      <body name="l_hip" pos="0 0.1 -0.05">
        <joint name="l_hip" type="ball"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.42" size="0.06"/>
        <body name="l_knee" pos="0 0 -0.42">
          <joint name="l_knee" type="ball"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.4" size="0.05"/>
          <geom type="box" pos="0.06 0 -0.44" size="0.11 0.045 0.03"/>
        </body>
      </body>
      <body name="r_hip" pos="0 -0.1 -0.05">
        <joint name="r_hip" type="ball"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.42" size="0.06"/>
        <body name="r_knee" pos="0 0 -0.42">
          <joint name="r_knee" type="ball"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.4" size="0.05"/>
          <geom type="box" pos="0.06 0 -0.44" size="0.11 0.045 0.03"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
