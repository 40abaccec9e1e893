# Parameters of the MujocoWorld nodelet (the world itself is configured by config/scenes/*.yaml).
# launch/world.launch passes this file as ~config_file; ROS params of the same name override.
world_nodelet:
  lockstep: true               # wait for every vehicle's command for step k before stepping
  lockstep_timeout: 2.0        # s wall: no command for the open step -> ROS_FATAL, the world stops
  startup_timeout: 60.0        # s wall: every vehicle must answer step 0 within this
  startup_resend: 0.2          # s wall: step 0 is re-sent to vehicles that came up late
  real_time_factor: 0.0        # pacing target (1 = real time); 0 = as fast as lockstep allows
  end_time: 0.0                # s sim time after which the world stops; 0 = run until shut down
  ground_truth_decimation: 1   # ground truth and tf every n-th control step (100 Hz / n)
  marker_rate: 20.0            # Hz wall, payload and wire markers (only with a subscriber)
  rtf_report_period: 10.0      # s wall between real-time-factor log lines
  shutdown_on_failure: true    # a stopped world ends its process (the launch marks it required)
