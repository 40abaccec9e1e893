# sim_landing (paper V-D): driver parameters (launch args override some).
start_position: [0.0, 0.0, 1.0]   # m, desired pose while the FSM calibrates and engages
landing_target_z: -0.3            # m, end of the descent: 0.35 m below the resting height
                                  # (0.045 m, prop-guard half-height), so that the MPC presses
                                  # the vehicle onto the floor (the MPC's flight volume for this
                                  # scenario reaches z = -0.5: config/scenarios/linear_mpc_landing.yaml)
descent_speed: 0.3                # m/s
descent_ramp_time: 0.5            # s, smooth speed changes at both ends
contact_force_threshold: 0.5      # N, true F_z above this is touchdown (truth has no noise)
observe_after_disengage: 3.0      # s on the ground after the FSM disengaged
engage_timeout: 20.0              # s (sim) for the FSM to engage by itself
