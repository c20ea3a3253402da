#!/usr/bin/env bash
# Installs the Debian 12 packages crush needs that are missing (apt-get; as root or with sudo).
# Usage: scripts/install-deps.sh [build] [test] [bench] [plot] [mpi] [fuzz] [docs] [yade]   (default: build test bench plot)
set -euo pipefail

declare -A sets=(
  [build]="cmake g++ make libeigen3-dev libboost-dev libcli11-dev nlohmann-json3-dev"
  [test]="catch2 python3"
  [bench]="libbenchmark-dev"
  [plot]="python3 python3-matplotlib"
  [mpi]="libopenmpi-dev openmpi-bin"
  [fuzz]="clang libclang-rt-14-dev"
  [docs]="doxygen"
  [yade]="yade"
)
wanted=("$@")
[ ${#wanted[@]} -gt 0 ] || wanted=(build test bench plot)

missing=()
for s in "${wanted[@]}"; do
  [ -n "${sets[$s]+x}" ] || { echo "install-deps: unknown package set '$s' (known: ${!sets[*]})" >&2; exit 2; }
  for p in ${sets[$s]}; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
