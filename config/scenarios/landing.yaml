# sim_landing (paper V-D): driver parameters (launch args override some).
start_position: [0.0, 0.0, 1.0]   # m, desired pose while the FSM calibrates and engages
landing_target_z: -0.55           # m, end of the descent: 0.595 m below the resting height
                                  # (0.045 m, prop-guard half-height), beyond the slave's z
                                  # max_deviation (0.5 m): its compliant reference stays below
                                  # the floor, so the MPC presses the vehicle onto it and the
                                  # ground reaction passes F_bar (the vehicle's flight volume,
                                  # config/linear_mpc.yaml, reaches z = -0.6)
descent_speed: 0.5                # m/s: the floor is met at 0.5 m/s, so the MPC presses at once and
                                  # F_z passes F_bar within ~10 ms of the touchdown
descent_ramp_time: 0.5            # s, smooth speed changes at both ends
contact_force_threshold: 0.5      # N, true F_z above this is touchdown (truth has no noise)
observe_after_disengage: 3.0      # s on the ground after the FSM disengaged
experiment_start: 5.0             # s (sim), planned: the FSM calibrates (2 s) and engages before
