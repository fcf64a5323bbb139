#!/usr/bin/env bash
# Installs every Debian package tcbench needs, and only what is missing.
# Safe to run repeatedly; needs root (or sudo) on Debian 12.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libtbb-dev coinor-libipopt-dev libfmt-dev
  libbenchmark-dev libgtest-dev libgmock-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
  gnuplot-nox clang-format
)
# Optional extras for the sanitizer and fuzzing jobs; only installed when asked.
if [[ "${TCBENCH_SETUP_EXTRAS:-0}" == 1 ]]; then
  packages+=(clang libclang-rt-14-dev)
fi

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  if [[ "$status" != *"install ok installed"* ]]; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "tools/setup.sh: all ${#packages[@]} packages present"
  exit 0
fi

echo "tools/setup.sh: installing ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
