#!/usr/bin/env bash
# Installs the Debian packages FullAct needs, only those that are missing. Quiet when all is there.
set -euo pipefail
pkgs=(cmake make g++ libeigen3-dev googletest libgtest-dev libgmock-dev libbenchmark-dev
      libyaml-cpp-dev nlohmann-json3-dev libcli11-dev python3 python3-numpy python3-matplotlib
      nodejs clang libclang-rt-14-dev clang-format
      gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
# Some Node.js builds ship npm inside the nodejs package, others as Debian's separate npm package.
command -v npm >/dev/null 2>&1 || missing+=(npm)
[ ${#missing[@]} -eq 0 ] && exit 0
echo "deps: installing ${missing[*]}"
SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
