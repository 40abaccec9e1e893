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
    echo "[demo] scenario '${scenario}' finished. Metrics (${out}/metrics.json):"
    python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); [print(f"  {k:32s} {v:.4g}" if isinstance(v,(int,float)) else f"  {k:32s} {v}") for k,v in sorted(d.items())]' "${out}/metrics.json"
    if [ "${scenario}" = transport ]; then
      python3 - "${out}/metrics.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
done = "COMPLETED" if m["completed"] == 1 else "NOT completed"
print("[demo] transport %s: the slave followed the master through the tube alone (no link);"
      % done)
print("[demo]   payload %.2f m from its goal, path RMS %.2f m; slave altitude loss %.3f m vs "
      "F_z/k_z = %.3f m predicted; force estimate RMS error %.2f N"
      % (m["payload_goal_error_m"], m["payload_path_rms_m"], m["slave_altitude_loss_m"],
         m["predicted_altitude_loss_m"], m["slave_force_rms_error_N"]))
PY
    fi
    echo "[demo] plots and time series:"
    ls -1 "${out}"/*.png "${out}"/*.csv 2>/dev/null | sed 's/^/  /'
    [ "${scenario}" = transport ] || echo "[demo] note: the two-vehicle transport scenario does not exist yet; this was '${scenario}'."
    exit 0
  fi
done

echo "[demo] no closed-loop scenario exists yet. What exists is the vehicle model library;"
echo "[demo] running its tests and benchmark instead:"
"${PFC_BUILD_DIR:-${root}/build}/devel/lib/passive_force_control/test_model" --gtest_brief=1
bash "${root}/scripts/run_benchmarks.sh"
