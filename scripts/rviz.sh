#!/usr/bin/env bash
# `make rviz`: the transport scenario paced in real time with rviz showing the vehicles, the
# tube and wires, estimated (markers) and true (WrenchStamped) force arrows, the MPC predictions.
# Needs a display (DISPLAY set); for a headless screenshot run it under `xvfb-run -s "-screen 0
# 1280x800x24"`. SCENARIO=leash|hover|... picks another sim_<name>.launch.
set -euo pipefail
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:${PATH}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck disable=SC1091
source "${root}/scripts/env.sh"
if [ -z "${DISPLAY:-}" ]; then
  echo "make rviz: no DISPLAY; run it on a desktop or under xvfb-run" >&2
  exit 1
fi
scenario="${SCENARIO:-transport}"
exec roslaunch passive_force_control "sim_${scenario}.launch" rviz:=true \
  out_dir:="${OUT_DIR:-${root}/out/rviz_${scenario}}" seed:="${SEED:-1}"
