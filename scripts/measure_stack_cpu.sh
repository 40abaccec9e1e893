#!/usr/bin/env bash
# Measures the CPU share of one vehicle's whole stack (its nodelet manager: bridge, estimator,
# admittance, MPC and their ROS/LCM plumbing) while the transport flies in real time.
#   bash scripts/measure_stack_cpu.sh [mav_name=firefly2] [seconds=25]
# Prints "<mav> manager CPU: X % of one core over N s". Needs `make build` first.
set -euo pipefail
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:${PATH}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mav="${1:-firefly2}"
seconds="${2:-25}"
# shellcheck disable=SC1091
source "${root}/scripts/env.sh"
out="$(mktemp -d)"
roslaunch -p 11597 passive_force_control sim_transport.launch out_dir:="${out}" \
  real_time_factor:=1 lcm_url:='udpm://239.255.76.67:7797?ttl=0' >"${out}/launch.log" 2>&1 &
launch_pid=$!
trap 'kill -INT ${launch_pid} 2>/dev/null || true; wait ${launch_pid} 2>/dev/null || true' EXIT
pid=""
for _ in $(seq 1 100); do
  pid="$(pgrep -f "__name:=${mav}_manager" | head -1 || true)"
  [ -n "${pid}" ] && break
  sleep 0.2
done
[ -n "${pid}" ] || { echo "no ${mav}_manager process; see ${out}/launch.log" >&2; exit 1; }
sleep 8  # start-up, first lift
hz="$(getconf CLK_TCK)"
t1="$(awk '{print $14 + $15}' "/proc/${pid}/stat")"
sleep "${seconds}"
t2="$(awk '{print $14 + $15}' "/proc/${pid}/stat")"
python3 -c "import sys; t1, t2, hz, s = map(float, sys.argv[1:]); print('%s manager CPU: %.1f %% of one core over %.0f s' % ('${mav}', 100.0 * (t2 - t1) / hz / s, s))" \
  "${t1}" "${t2}" "${hz}" "${seconds}"
