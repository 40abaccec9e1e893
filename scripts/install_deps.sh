#!/usr/bin/env bash
# Installs what the project needs on Debian 12: the Debian packages in scripts/apt-packages.txt,
# then any extra step in scripts/deps.d/*.sh (for example a QP solver from PyPI).
# Idempotent: a no-op in a few seconds when everything is present.
set -euo pipefail
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:${PATH}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"

mapfile -t wanted < <(grep -vE '^\s*(#|$)' "${here}/apt-packages.txt")
missing=()
for pkg in "${wanted[@]}"; do
  if ! dpkg-query -W -f='${Status}' "${pkg}" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("${pkg}")
  fi
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "[deps] installing ${#missing[@]} Debian packages: ${missing[*]}"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then sudo_cmd=(sudo); else
      echo "[deps] ERROR: not root and no sudo: install these packages by hand: ${missing[*]}" >&2
      exit 1
    fi
  fi
  export DEBIAN_FRONTEND=noninteractive
  if ! "${sudo_cmd[@]}" apt-get update -qq; then
    echo "[deps] ERROR: apt-get update failed (network or sources?)" >&2
    exit 1
  fi
  if ! "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/tmp/pfc-apt.log 2>&1; then
    tail -30 /tmp/pfc-apt.log >&2
    echo "[deps] ERROR: apt-get install failed; see /tmp/pfc-apt.log" >&2
    exit 1
  fi
fi

for step in "${here}"/deps.d/*.sh; do
  [ -e "${step}" ] || continue
  bash "${step}"
done
echo "[deps] all dependencies present"
