#!/usr/bin/env bash
# Builds the libFuzzer harnesses of test/fuzz with clang-14 (ASan + UBSan) and runs each for a
# fixed time budget. Any crash, leak, sanitizer report, timeout or violated property fails.
#   FUZZ_SECONDS    budget per harness (default 60; the ctest entry uses a few seconds)
#   FUZZ_BUILD_DIR  build directory (default build-fuzz); its corpus/ keeps what was found
#   FUZZ_HARNESSES  space-separated subset (default: all)
#   FUZZ_JOBS       compile jobs (default 2)
set -euo pipefail
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:${PATH}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${FUZZ_SECONDS:-60}"
build="$(realpath -m "${FUZZ_BUILD_DIR:-${root}/build-fuzz}")"
all="lcm_decode message_checks firefly_parameters force_estimator_parameters
     admittance_parameters linear_mpc_parameters layered_config world_config scene_generator
     world_checkpoint"
harnesses="${FUZZ_HARNESSES:-${all}}"

cxx="$(command -v clang++-14 || true)"
if [ -z "${cxx}" ] || [ ! -e "$(dirname "$(realpath "${cxx}")")/../lib/clang/14.0.6/lib/linux/libclang_rt.fuzzer-x86_64.a" ]; then
  echo "[fuzz] ERROR: clang-14 with libFuzzer missing (apt-get install clang-14 libfuzzer-14-dev libclang-rt-14-dev)" >&2
  exit 1
fi
launcher=()
if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER="$(command -v ccache)"); fi

mkdir -p "${build}"
touch "${build}/CATKIN_IGNORE"  # a build tree inside the package: not for catkin_lint
if [ ! -f "${build}/CMakeCache.txt" ]; then
  env -u CMAKE_PREFIX_PATH cmake -S "${root}/test/fuzz" -B "${build}" -DCMAKE_CXX_COMPILER="${cxx}" \
    "${launcher[@]}" >"${build}/configure.log" 2>&1 || { tail -30 "${build}/configure.log"; exit 1; }
fi
cmake --build "${build}" -j"${FUZZ_JOBS:-2}" -- --no-print-directory >"${build}/build.log" 2>&1 ||
  { grep -E "error|Error" -A3 "${build}/build.log" | head -40; exit 1; }

# Leaks fail the run (libFuzzer's -detect_leaks=1 default); UBSan stops at the first report.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:symbolize=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
failed=()
for name in ${harnesses}; do
  seeds="${root}/test/fuzz/${name}"
  work="${build}/corpus/${name}"
  artifacts="${build}/artifacts/${name}"
  mkdir -p "${work}" "${artifacts}" "${seeds}"
  log="${build}/${name}.log"
  # New inputs go to the first directory (the build's), the seeds stay as committed.
  if "${build}/fuzz_${name}" -max_total_time="${seconds}" -timeout=30 -rss_limit_mb=2048 \
      -max_len=8192 -print_final_stats=1 -artifact_prefix="${artifacts}/" \
      "${work}" "${seeds}" >"${log}" 2>&1; then
    runs="$(grep -m1 -oE 'stat::number_of_executed_units: *[0-9]+' "${log}" | grep -oE '[0-9]+$' || echo '?')"
    cov="$(grep -oE 'cov: [0-9]+' "${log}" | tail -1 || true)"
    echo "[fuzz] ${name}: ok, ${runs} inputs in ${seconds} s, ${cov}"
  else
    echo "[fuzz] ${name}: FAILED (log ${log}, inputs in ${artifacts}/)" >&2
    grep -E "ERROR|SUMMARY|property violated|terminate|what\(\)|#[0-9]+ 0x" "${log}" | head -25 >&2 || true
    failed+=("${name}")
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "[fuzz] ${#failed[@]} harness(es) failed: ${failed[*]}" >&2
  exit 1
fi
echo "[fuzz] all ${harnesses//[$'\n ']/ } harnesses clean" | tr -s ' '
