#!/usr/bin/env bash
# Installs what lcrun needs on Debian 12 (as root, or with sudo) and configures + builds it.
#   scripts/setup.sh [release|asan]      -> build/<kind>/
set -euo pipefail
cd "$(dirname "$0")/.."
kind=${1:-release}

packages=(g++ clang cmake ninja-build pkg-config libeigen3-dev libnlopt-dev libnlopt-cxx-dev
          libyaml-cpp-dev libgtest-dev libgmock-dev libcli11-dev nlohmann-json3-dev
          libclang-rt-14-dev liburdfdom-dev liborocos-kdl-dev python3)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

case "$kind" in
  release) flags=(-DCMAKE_BUILD_TYPE=Release) ;;
  asan)    flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DLC_SANITIZE=ON) ;;
  *) echo "setup: unknown build kind '$kind' (release|asan)" >&2; exit 2 ;;
esac
cmake -S . -B "build/$kind" -G Ninja "${flags[@]}" >/dev/null
cmake --build "build/$kind" -j "$(nproc)"
