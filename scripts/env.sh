# Source this file to get a shell where roslaunch/rostest/rosrun find passive_force_control:
#   source scripts/env.sh            (after `make build`)
# It puts Debian's /usr/bin first (a pyenv python3 lacks the ROS modules) and sources the
# build's devel space. Safe under `set -u`.
_pfc_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
_pfc_build="${PFC_BUILD_DIR:-${_pfc_root}/build}"
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:${PATH}"
if [ ! -f "${_pfc_build}/devel/setup.bash" ]; then
  echo "scripts/env.sh: ${_pfc_build}/devel/setup.bash not found; run 'make build' first" >&2
  return 1 2>/dev/null || exit 1
fi
case "$-" in *u*) _pfc_had_u=1; set +u ;; *) _pfc_had_u=0 ;; esac
# shellcheck disable=SC1091
source "${_pfc_build}/devel/setup.bash"
[ "${_pfc_had_u}" = 1 ] && set -u
export ROS_HOME="${ROS_HOME:-${_pfc_root}/out/ros}"
export ROSCONSOLE_FORMAT='[${severity}] [${time}] [${node}]: ${message}'
unset _pfc_root _pfc_build _pfc_had_u
