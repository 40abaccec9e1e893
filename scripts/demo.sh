#!/usr/bin/env bash
# `make demo`: runs the most complete end-to-end job the package has, then says what it showed.
# The two-vehicle transport (launch/sim_transport.launch) when it exists; otherwise the most
# complete scenario that does, in this order. It never pretends: it prints which one ran.
set -euo pipefail
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:${PATH}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$(mkdir -p "${OUT_DIR:-${root}/out/demo}" && cd "${OUT_DIR:-${root}/out/demo}" && pwd)"
seed="${SEED:-1}"
# shellcheck disable=SC1091
source "${root}/scripts/env.sh"

for scenario in transport leash hover; do
  if [ -f "${root}/launch/sim_${scenario}.launch" ]; then
    echo "[demo] running scenario '${scenario}' (seed ${seed}) headless, lockstep; output in ${out}"
    rm -f "${out}/metrics.json"
    roslaunch -p "${PFC_DEMO_PORT:-11411}" passive_force_control "sim_${scenario}.launch" \
      out_dir:="${out}" seed:="${seed}" rviz:=false
    if [ ! -f "${out}/metrics.json" ]; then
      echo "[demo] FAILED: the scenario wrote no ${out}/metrics.json" >&2
      exit 1
    fi
    echo "[demo] scenario '${scenario}' finished; every metric in ${out}/metrics.json"
    [ "${scenario}" = transport ] || python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); [print(f"  {k:32s} {v:.4g}" if isinstance(v,(int,float)) else f"  {k:32s} {v}") for k,v in sorted(d.items())]' "${out}/metrics.json"
    if [ "${scenario}" = transport ]; then
      python3 - "${out}/metrics.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
g = lambda k: m.get(k, float("nan"))
done = "COMPLETED" if m.get("completed") == 1 else "NOT completed"
print("[demo] transport %s: the slave followed the master through the tube alone (no link)." % done)
rows = [
    ("slave altitude loss, carry (m)", "%.3f" % g("slave_altitude_loss_m"),
     "F_z/k_z = %.3f from the true wire force; the paper: the slave sinks by F_z/k_z"
     % g("predicted_altitude_loss_m")),
    ("  error vs F_z/k_z", "%.0f %%" % (100 * g("altitude_loss_relative_error")), "-"),
    ("slave force estimate RMS error (N)", "%.2f" % g("slave_force_rms_error_N"),
     "- (vs world truth in the carry; the paper's Table I is a hover against a force sensor)"),
    ("payload path RMS (m)", "%.2f" % g("payload_path_rms_m"), "- (Fig. 9-10: paths)"),
    ("payload goal error (m)", "%.2f" % g("payload_goal_error_m"), "-"),
    ("max wire tension (N)", "%.1f" % g("max_wire_tension_N"), "- (Fig. 11: slave force)"),
    ("max tilt (deg)", "%.1f" % g("max_tilt_deg"), "-"),
]
w = max(len(r[0]) for r in rows)
print("[demo]   %-*s  %-9s  %s" % (w, "quantity", "measured", "paper"))
for name, value, paper in rows:
    print("[demo]   %-*s  %-9s  %s" % (w, name, value, paper))
PY
      # A fixed camera: the bag has no tf for a camera to follow.
      /usr/bin/python3 "${root}/scripts/make_rviz_config.py" --scenario transport \
        --target-frame "" --focal -1.2 0.4 1.2 --distance 7 \
        -o "${out}/replay.rviz" --replay "$(ls "${out}"/*.bag | tr '\n' ' ')" "${out}/replay.launch"
    fi
    echo "[demo] plots, time series and the flight log:"
    ls -1 "${out}"/*.png "${out}"/*.csv "${out}"/*.bag 2>/dev/null | sed 's/^/  /'
    if [ -f "${out}/replay.launch" ]; then
      echo "[demo] replay it in rviz (force arrows, FSM state; needs a display):"
      echo "  source scripts/env.sh && roslaunch ${out}/replay.launch"
    fi
    [ "${scenario}" = transport ] || echo "[demo] note: the two-vehicle transport scenario does not exist yet; this was '${scenario}'."
    exit 0
  fi
done

echo "[demo] no closed-loop scenario exists yet. What exists is the vehicle model library;"
echo "[demo] running its tests and benchmark instead:"
"${PFC_BUILD_DIR:-${root}/build}/devel/lib/passive_force_control/test_model" --gtest_brief=1
bash "${root}/scripts/run_benchmarks.sh"
