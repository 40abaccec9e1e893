<mujoco model="slow_timestep">
  <option timestep="0.002"/>
  <worldbody>
    <body name="firefly1"><freejoint/><geom type="sphere" size="0.1"/></body>
  </worldbody>
</mujoco>
