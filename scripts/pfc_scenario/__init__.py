"""Shared tooling of the scenario drivers (launch/sim_*.launch): time-stamped profiles, the
end-of-run handshake with the rosbag recorder, bag reading and the metrics/CSV/PNG outputs."""
