<!-- Shared by every scene: 1 kHz Euler physics, ENU world (z up), a floor, light and look.
     Included by the scene files; the world core overwrites vehicle masses and inertias from
     config/firefly.yaml at load time, so the numbers in the scenes are placeholders that
     match it. -->
<mujoco>
  <compiler angle="degree" coordinate="local" inertiafromgeom="false" autolimits="true"/>
  <!-- Euler: the world splits each step into mj_step1 / rotor forces / mj_step2. No air
       density: rotor drag is the world's own model (eq. 4). -->
  <option timestep="0.001" gravity="0 0 -9.81" integrator="Euler" density="0" viscosity="0"
          cone="pyramidal" jacobian="dense"/>
  <size njmax="400" nconmax="100" nstack="200000"/>
  <visual>
    <global offwidth="960" offheight="720" azimuth="120" elevation="-20"/>
    <quality shadowsize="2048"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.6 0.6 0.6" specular="0.1 0.1 0.1"/>
  </visual>
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.7 0.88" rgb2="0.96 0.97 0.99"
             width="256" height="256"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.84 0.86" rgb2="0.7 0.72 0.75"
             width="512" height="512"/>
    <material name="floor" texture="grid" texrepeat="10 10" reflectance="0.05"/>
    <material name="wall" rgba="0.75 0.65 0.55 0.6"/>
    <material name="carton" rgba="0.72 0.55 0.36 1"/>
    <material name="hand" rgba="0.95 0.75 0.6 1"/>
  </asset>
  <default>
    <!-- Nylon wire: a spatial tendon that may only get shorter than its length limit
         (slack), never longer; it carries no torque. The limit constraint's time constant
         models the wire's elasticity (a few mm of stretch under the payload's weight). -->
    <default class="wire">
      <tendon limited="true" width="0.004" rgba="0.15 0.15 0.15 1" solreflimit="0.02 1"
              solimplimit="0.95 0.99 0.001" margin="0"/>
    </default>
  </default>
  <worldbody>
    <light name="sun" pos="0 0 6" dir="0 0 -1" directional="true" diffuse="0.5 0.5 0.5"/>
    <geom name="floor" type="plane" size="12 12 0.1" material="floor"/>
  </worldbody>
</mujoco>
