#!/usr/bin/env bash
# `make screenshots`: runs scenarios under Xvfb with rviz (the generated config of each) and saves
# a PNG of the screen at a moment that shows the forces: docs/img/rviz_transport.png (the tube
# carried, the master pulling), rviz_wall_collision.png (just after the impact),
# rviz_leash.png (the hand dragging the vehicle).
#   scripts/rviz_screenshot.sh [SCENARIO ...]     (default: transport wall_collision leash)
# IMG_DIR=docs/img, OUT_DIR=out/screenshots (scenario outputs), SEED=1, RTF (pacing),
# FORCE_SCALE (m/N, the arrows' scale for every scenario, /pfc_rviz/force_scale; named in the
# display; default per scenario below),
# COVARIANCE=false (true: the force covariance ellipsoids).
set -euo pipefail
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:${PATH}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
img_dir="${IMG_DIR:-${root}/docs/img}"
out_root="${OUT_DIR:-${root}/out/screenshots}"
mkdir -p "${img_dir}" "${out_root}"
scenarios=("$@")
[ ${#scenarios[@]} -gt 0 ] || scenarios=(transport wall_collision leash)

# When to take the picture: "time T" (sim s), "collision D" (D s after the FSM entered COLLISION),
# "tension N" (a wire first pulls N newtons; at sim time 40 s at the latest).
# Then the pacing (real-time factor: the impact lasts 0.1 s, so the wall run is slowed down to
# let rviz draw the markers of that moment) and the arrows' scale in m/N (a 35 N impact and a
# 2 N wire pull on one screen).
moment() {
  case "$1" in
    transport) echo "time 24 ${RTF:-1} ${FORCE_SCALE:-0.25}" ;;
    wall_collision) echo "collision 0.0 ${RTF:-0.05} ${FORCE_SCALE:-0.05}" ;;
    leash) echo "tension 1.5 ${RTF:-1} ${FORCE_SCALE:-0.15}" ;;
    force_accuracy) echo "time 12 ${RTF:-1} ${FORCE_SCALE:-0.25}" ;;
    landing) echo "time 10 ${RTF:-1} ${FORCE_SCALE:-0.25}" ;;
    transport_n) echo "time 6 ${RTF:-1} ${FORCE_SCALE:-0.25}" ;;
    *) echo "time 10 ${RTF:-1} ${FORCE_SCALE:-0.25}" ;;
  esac
}

if [ -z "${PFC_IN_XVFB:-}" ]; then
  # Re-run under one X server for all scenarios (-a: a free display number).
  exec env PFC_IN_XVFB=1 xvfb-run -a -s "-screen 0 1280x800x24" bash "$0" "${scenarios[@]}"
fi

# shellcheck disable=SC1091
source "${root}/scripts/env.sh"
# shellcheck disable=SC1091
source "${root}/scripts/rviz_master.sh"
port=$((11400 + RANDOM % 500))
export ROS_MASTER_URI="http://localhost:${port}"
status=0
for scenario in "${scenarios[@]}"; do
  out_dir="${out_root}/${scenario}"
  rm -rf "${out_dir}" && mkdir -p "${out_dir}"
  config="${out_dir}/pfc_${scenario}.rviz"
  read -r kind value pace scale <<<"$(moment "${scenario}")"
  launch_file="$(/usr/bin/python3 "${root}/scripts/make_rviz_config.py" --scenario "${scenario}" \
    -o "${config}" --launch-dir "${out_dir}" --force-scale "${scale}")"
  # Our own master first, so that the arrows' scale is set before the vehicles load.
  pfc_start_master "${port}" "${scale}" "${COVARIANCE:-false}" "${out_dir}/roscore.log"
  echo "[screenshot] ${scenario}: waiting for ${kind} ${value} (logs in ${out_dir})"
  roslaunch -p "${port}" "${launch_file}" rviz:=false real_time_factor:="${pace}" \
    out_dir:="${out_dir}" seed:="${SEED:-1}" >"${out_dir}/roslaunch.log" 2>&1 &
  launch_pid=$!
  rviz -d "${config}" >"${out_dir}/rviz.log" 2>&1 &
  rviz_pid=$!
  png="${img_dir}/rviz_${scenario}.png"
  if /usr/bin/python3 - "${kind}" "${value}" <<'EOF'
import sys, time
import rospy
from rosgraph_msgs.msg import Clock
kind, value = sys.argv[1], float(sys.argv[2])
rospy.init_node("screenshot_wait", anonymous=True, disable_signals=True)
deadline = time.time() + 600.0  # wall s: a scenario that never gets there fails the shot
state = {"t": 0.0, "hit": None, "tension": 0.0}
rospy.Subscriber("/clock", Clock, lambda m: state.__setitem__("t", m.clock.to_sec()))
if kind == "tension":
    from std_msgs.msg import Float64MultiArray
    rospy.Subscriber("/ground_truth/wire_tensions", Float64MultiArray,
                     lambda m: state.__setitem__("tension", max(m.data) if m.data else 0.0))
if kind == "collision":
    from passive_force_control.msg import AdmittanceStatus
    def on_status(m):
        if m.state == AdmittanceStatus.COLLISION and state["hit"] is None:
            state["hit"] = state["t"]
    rospy.Subscriber("/firefly1/status", AdmittanceStatus, on_status)
while time.time() < deadline:
    if kind == "time" and state["t"] >= value:
        break
    if kind == "collision" and state["hit"] is not None and state["t"] >= state["hit"] + value:
        break
    if kind == "tension" and (state["tension"] >= value or state["t"] >= 40.0):
        break
    time.sleep(0.02)
else:
    sys.exit("timed out at sim time %.2f" % state["t"])
time.sleep(0.4)  # rviz draws the latest markers (10 Hz vehicle, 20 Hz world)
print("[screenshot] sim time %.2f" % state["t"])
EOF
  then
    import -window root "${png}"
    echo "[screenshot] ${png}"
  else
    echo "[screenshot] ${scenario}: no picture (see ${out_dir}/roslaunch.log)" >&2
    status=1
  fi
  kill "${rviz_pid}" 2>/dev/null || true
  kill -INT "${launch_pid}" 2>/dev/null || true
  wait "${launch_pid}" 2>/dev/null || true
  wait "${rviz_pid}" 2>/dev/null || true
  kill -INT "${master_pid}" 2>/dev/null || true
  wait "${master_pid}" 2>/dev/null || true
done
exit "${status}"
