#!/usr/bin/env bash
# Installs every Debian package that building, testing, cross-building and benchmarking need.
# Idempotent and non-interactive: a second run only checks and exits quickly.
set -euo pipefail

host_packages=(
  build-essential cmake ninja-build pkg-config git file binutils
  libeigen3-dev libcmocka-dev libbenchmark-dev
  libtomlplusplus-dev libcli11-dev libcairo2-dev nlohmann-json3-dev
  python3-numpy python3-dev pybind11-dev valgrind
  chromium clang libclang-rt-14-dev
  cyclonedds-dev cyclonedds-tools
  g++-aarch64-linux-gnu g++-arm-linux-gnueabihf qemu-user-static
  user-mode-linux kmod can-utils iproute2
)
arm64_packages=(libcmocka-dev:arm64)

missing() {
  local p
  for p in "$@"; do
    dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null | grep -q '^install ok installed$' || echo "$p"
  done
}

as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }

export DEBIAN_FRONTEND=noninteractive
if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  as_root dpkg --add-architecture arm64
fi

mapfile -t need < <(missing "${host_packages[@]}" "${arm64_packages[@]}")
if [ "${#need[@]}" -eq 0 ]; then
  echo "install-deps: all packages present"
  exit 0
fi

echo "install-deps: installing ${need[*]}"
as_root apt-get update -qq
as_root apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
echo "install-deps: done"
