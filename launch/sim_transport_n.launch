<!-- The N-vehicle transport: 1 master + n-1 slaves (k_x = k_y = 0, k_z > 0, the
     two-vehicle transport's slave configuration) carry a 2 m square plate of 1.5 kg on 1 m
     wires at its corners/edge, with no communication. Each vehicle's stack runs under its own
     ROS master (as on separate onboard computers), the world under another: one roslaunch
     cannot start several masters, so this runs scripts/run_transport_n.py, which starts one
     roscore + roslaunch per master (launch/include/transport_n_{world,vehicle}.launch), tears
     them all down at the end and exits non-zero on failure (docs/multi_master.md). Writes
     out_dir/metrics.json, transport_n.csv, transport_n_xy.png, transport_n_slaves.png and the
     flight logs (world.bag, fireflyI.bag).
       roslaunch passive_force_control sim_transport_n.launch n:=6 seed:=2 out_dir:=/tmp/tn6 -->
<launch>
  <arg name="n" default="4" doc="vehicles, 3..6 (1 master + n-1 slaves)"/>
  <arg name="seed" default="1"/>
  <arg name="estimator" default="vi" doc="state-estimate stand-in: vi (paper) or mocap"/>
  <arg name="payload" default="1.5" doc="kg, the plate's mass (refused with the thrust margin if the vehicles cannot lift it)"/>
  <arg name="mismatch" default="" doc="model mismatch fraction (world.launch); empty keeps the scene's"/>
  <arg name="scene_config" default="$(find passive_force_control)/config/scenes/transport_n.yaml" doc="the scene the launcher generates from (the imperfect world; config/scenes/ideal/transport_n.yaml: its ideal twin)"/>
  <arg name="out_dir" default="/tmp/pfc_transport_n"/>
  <arg name="lcm_url" default="" doc="empty: a private port with ttl=0"/>
  <arg name="timeout" default="900" doc="s wall for the whole run"/>
  <arg name="require_completed" default="false" doc="the launcher exits 1 unless the transport completed"/>
  <arg name="driver_required" default="true" doc="the launch ends with the launcher (false inside rostest)"/>

  <node pkg="passive_force_control" type="run_transport_n.py" name="transport_n_launcher"
        output="screen" required="$(arg driver_required)"
        args="--n $(arg n) --seed $(arg seed) --estimator $(arg estimator) --payload $(arg payload)
              --out-dir $(arg out_dir) --timeout $(arg timeout) --mismatch '$(arg mismatch)' --scene-config $(arg scene_config)
              --lcm-url '$(arg lcm_url)' --require-completed $(arg require_completed)"/>
</launch>
