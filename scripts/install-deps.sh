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
  user-mode-linux kmod can-utils iproute2 openssl
)
# The cross builds' target libraries, from Debian multiarch (Multi-Arch: same, so they sit beside
# the host's in /usr/lib/<triplet>): Cyclone DDS (libddsc, its security plugins and the CMake
# config) and toml++ for dfagent and dfbase; CMocka for the aarch64 tests run under qemu. idlc
# stays the host's (cyclonedds-tools above). armhf builds no tests, so it needs no CMocka.
# libc6:<arch> is the guest root qemu runs the programs on (-L / in toolchains/).
arm64_packages=(libc6:arm64 libcmocka-dev:arm64 cyclonedds-dev:arm64 libtomlplusplus-dev:arm64)
armhf_packages=(libc6:armhf cyclonedds-dev:armhf libtomlplusplus-dev:armhf)

missing() {
  local p
  for p in "$@"; do
    dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null | grep -q '^install ok installed$' || echo "$p"
  done
}

as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }

export DEBIAN_FRONTEND=noninteractive
for arch in arm64 armhf; do
  if ! dpkg --print-foreign-architectures | grep -qx "$arch"; then
    as_root dpkg --add-architecture "$arch"
  fi
done

mapfile -t need < <(missing "${host_packages[@]}" "${arm64_packages[@]}" "${armhf_packages[@]}")
if [ "${#need[@]}" -eq 0 ]; then
  echo "install-deps: all packages present"
  exit 0
fi

echo "install-deps: installing ${need[*]}"
# Always refresh the lists: a newly added architecture has none yet, and a Multi-Arch: same
# package must be installed at the host copy's version (apt may upgrade the host copy with it).
as_root apt-get update -qq
as_root apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
echo "install-deps: done"
