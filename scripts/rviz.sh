#!/usr/bin/env bash
# `make rviz SCENARIO=transport|leash|wall_collision|force_accuracy|landing|hover|transport_n`:
# the scenario paced in real time with rviz on a config generated for its vehicles
# (scripts/make_rviz_config.py): the MuJoCo geoms, wires coloured by tension, and per vehicle the
# estimated (green) and true (magenta) force arrows at 0.1 m/N, yaw torque arc, FSM state and
# |F|, admittance reference and MPC prediction. transport_n has no driver: its vehicles hover
# where they start (the N-vehicle scene on show).
# Needs a display (DISPLAY set); headless: scripts/rviz_screenshot.sh. RTF=1 (pacing), SEED=1,
# FORCE_SCALE=0.1 (m of arrow per N), COVARIANCE=false (true: force covariance ellipsoids).
set -euo pipefail
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:${PATH}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck disable=SC1091
source "${root}/scripts/env.sh"
# shellcheck disable=SC1091
source "${root}/scripts/rviz_master.sh"
if [ -z "${DISPLAY:-}" ]; then
  echo "make rviz: no DISPLAY; run it on a desktop, under xvfb-run, or use make screenshots" >&2
  exit 1
fi
scenario="${SCENARIO:-transport}"
out_dir="${OUT_DIR:-${root}/out/rviz_${scenario}}"
mkdir -p "${out_dir}"
config="${out_dir}/pfc_${scenario}.rviz"
scale="${FORCE_SCALE:-0.1}"
launch_file="$(/usr/bin/python3 "${root}/scripts/make_rviz_config.py" --scenario "${scenario}" \
  -o "${config}" --launch-dir "${out_dir}" --force-scale "${scale}")"
port="${ROS_PORT:-11311}"
export ROS_MASTER_URI="http://localhost:${port}"
pfc_start_master "${port}" "${scale}" "${COVARIANCE:-false}" "${out_dir}/roscore.log"

roslaunch -p "${port}" "${launch_file}" rviz:=false real_time_factor:="${RTF:-1}" out_dir:="${out_dir}" \
  seed:="${SEED:-1}" &
launch_pid=$!
# rviz waits for the master roslaunch starts; it is ours to stop when the scenario ends.
rviz -d "${config}" &
rviz_pid=$!
trap 'kill "${rviz_pid}" 2>/dev/null || true; kill -INT "${launch_pid}" 2>/dev/null || true
      kill -INT "${master_pid}" 2>/dev/null || true' EXIT
wait "${launch_pid}" || true
echo "make rviz: scenario ${scenario} ended (outputs in ${out_dir}); close rviz to return" >&2
wait "${rviz_pid}" || true
