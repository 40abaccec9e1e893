#!/usr/bin/env bash
# Installs the QP solvers of the linear MPC from PyPI wheels that ship C++ headers, shared
# libraries and CMake configs ("cmeel" layout), into the git-ignored .deps/ of the repository:
#   qpOASES 3.2.2 (cmeel-qpoases): the MPC's solver (active set, hot start), libqpOASES.so
#   ProxQP 0.8.0 (proxsuite):      header-only alternative, measured by bench_mpc
# .deps/prefix -> .deps/pip/cmeel.prefix is what the Makefile puts on CMAKE_PREFIX_PATH.
# Idempotent: does nothing when both are present at the pinned versions.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
target="${root}/.deps/pip"
prefix="${target}/cmeel.prefix"
packages=("cmeel-qpoases==3.2.2" "proxsuite==0.8.0")

have() {
  [ -f "${prefix}/lib/cmake/qpOASES/qpOASESConfig.cmake" ] &&
    [ -f "${prefix}/include/proxsuite/proxqp/dense/dense.hpp" ] &&
    [ -d "${target}/cmeel_qpoases-3.2.2.dist-info" ] &&
    [ -d "${target}/proxsuite-0.8.0.dist-info" ]
}

if ! have; then
  # Any python3 with pip works for --target (a pyenv one too); Debian's needs python3-pip.
  py=""
  for candidate in python3 /usr/bin/python3; do
    if command -v "${candidate}" >/dev/null 2>&1 && "${candidate}" -m pip --version >/dev/null 2>&1; then
      py="${candidate}"
      break
    fi
  done
  if [ -z "${py}" ]; then
    echo "[deps] ERROR: no python3 with pip found to install ${packages[*]} (apt-get install python3-pip)" >&2
    exit 1
  fi
  echo "[deps] installing ${packages[*]} into ${target}"
  mkdir -p "${target}"
  # --no-deps: only the C++ parts are used; numpy/scipy of proxsuite's Python binding are not.
  PIP_BREAK_SYSTEM_PACKAGES=1 "${py}" -m pip install --quiet --disable-pip-version-check \
    --no-deps --upgrade --target "${target}" "${packages[@]}"
  have || { echo "[deps] ERROR: QP solver wheels installed but files are missing in ${prefix}" >&2; exit 1; }
fi
ln -sfn "pip/cmeel.prefix" "${root}/.deps/prefix"
