# Sourced by scripts/rviz.sh and scripts/rviz_screenshot.sh: starts a ROS master on port $1 and
# sets the VehicleMarkers' shared parameters before any vehicle loads (roslaunch -p $1 then uses
# this master): /pfc_rviz/force_scale $2 (m/N), /pfc_rviz/show_covariance $3 (true|false).
# Sets master_pid (the caller stops it: kill -INT "${master_pid}").
pfc_start_master() {
  local port="$1" scale="$2" covariance="$3" log="$4"
  roscore -p "${port}" >"${log}" 2>&1 &
  master_pid=$!
  local _
  for _ in $(seq 60); do
    ROS_MASTER_URI="http://localhost:${port}" rosparam set /pfc_rviz/force_scale "${scale}" \
      2>/dev/null && break
    sleep 0.5
  done
  ROS_MASTER_URI="http://localhost:${port}" rosparam set /pfc_rviz/show_covariance "${covariance}"
}
