#!/usr/bin/env bash
# Runs a command where SocketCAN works, with DFCOV_VCAN_COUNT fresh vcan interfaces
# (default 2) named "${DFCOV_VCAN_PREFIX}0", "${DFCOV_VCAN_PREFIX}1", ...:
#   - natively when this kernel has CAN and we may create vcan interfaces (uniquely named,
#     deleted afterwards);
#   - otherwise inside user-mode Linux (Debian's user-mode-linux), which has the CAN modules,
#     mounts the host filesystem and runs the command unchanged.
# Never skips: if neither works, the command fails. DFCOV_CAN_RUNNER=native|uml forces a way.
# Inside user-mode Linux, every clock read would be a system call (it has no working vDSO): the
# command's processes get scripts/lib/uml-clock.c preloaded, which reads the clock in user space
# as a native kernel's vDSO does (docs/processes.md). DFCOV_UML_CLOCK=kernel leaves it out.
# Usage: run-with-vcan.sh COMMAND [ARG ...]   (exit status is the command's)
set -uo pipefail

count=${DFCOV_VCAN_COUNT:-2}
runner=${DFCOV_CAN_RUNNER:-auto}
[ "$#" -gt 0 ] || { echo "usage: $0 COMMAND [ARG ...]" >&2; exit 2; }

native_can_works() {
  local probe="dfcp$$"
  ip link add dev "$probe" type vcan 2>/dev/null || return 1
  ip link delete "$probe" 2>/dev/null
  return 0
}

run_native() {
  local prefix="dfc$$_"  # unique per run: natively, interfaces are shared by every process
  echo "run_with_vcan: native SocketCAN, interfaces ${prefix}0..$((count - 1))"
  local i rc
  for ((i = 0; i < count; i++)); do
    ip link add dev "${prefix}${i}" type vcan && ip link set "${prefix}${i}" up || return 1
  done
  DFCOV_VCAN_PREFIX="$prefix" "$@"
  rc=$?
  for ((i = 0; i < count; i++)); do ip link delete "${prefix}${i}" 2>/dev/null; done
  return "$rc"
}

run_uml() {
  command -v linux.uml >/dev/null || { echo "run_with_vcan: no CAN in this kernel and no linux.uml" >&2; return 1; }
  echo "run_with_vcan: this kernel has no CAN; running inside user-mode Linux with $count vcan interface(s)"
  local work
  work=$(mktemp -d "${TMPDIR:-/tmp}/dfcov-uml.XXXXXX")
  export -p > "$work/env.sh"
  local preload=""
  if [ "${DFCOV_UML_CLOCK:-user}" != kernel ] && [ "$(uname -m)" = x86_64 ]; then
    if cc -O2 -shared -fPIC -o "$work/uml-clock.so" "$(dirname "${BASH_SOURCE[0]}")/lib/uml-clock.c" 2>"$work/cc.log"; then
      preload="$work/uml-clock.so"
    else
      echo "run_with_vcan: could not build the user-space clock (every clock read stays a system call):" >&2
      cat "$work/cc.log" >&2
    fi
  fi
  printf '%q ' "$@" > "$work/command"
  cat > "$work/init" <<INIT
#!/bin/bash
# Runs as PID 1 of the user-mode kernel: mount what the tests need, load CAN, run, record, halt.
export PATH=/usr/sbin:/usr/bin:/sbin:/bin
mount -t proc proc /proc
mount -t sysfs sysfs /sys
ip link set lo up
modules=/usr/lib/uml/modules/\$(uname -r)/kernel
for m in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko \
         net/sched/sch_tbf.ko; do
  insmod "\$modules/\$m" || echo "run_with_vcan: insmod \$m failed"
done
source "$work/env.sh"
export DFCOV_VCAN_PREFIX=vcan DFCOV_CAN_RUNNER_USED=uml
[ -n "$preload" ] && export LD_PRELOAD="$preload\${LD_PRELOAD:+:\$LD_PRELOAD}"
for ((i = 0; i < $count; i++)); do ip link add dev vcan\$i type vcan && ip link set vcan\$i up; done
cd "$PWD"
eval "\$(cat "$work/command")"
echo \$? > "$work/status"
sync
halt -f
INIT
  chmod +x "$work/init"
  # The UML kernel's own console noise is dropped (quiet); the command's output arrives on stdout,
  # line by line (sed -u: a progress line must not wait for a buffer to fill).
  # DFCOV_UML_ARGS: extra kernel arguments (e.g. time-travel=inf-cpu), for experiments.
  linux.uml mem=768M loglevel=1 ${DFCOV_UML_ARGS:-} rootfstype=hostfs rootflags=/ rw init="$work/init" \
    con=null con0=fd:0,fd:1 </dev/null 2>"$work/uml.log" |
    sed -u -E -e 's/\r//g' -e '/^(SELinux: |mmapper_init|Failed to initialize ubd|Halting\.$|reboot: System halted)/d'
  local rc=1
  if [ -s "$work/status" ]; then
    rc=$(cat "$work/status")
  else
    echo "run_with_vcan: user-mode Linux ended without the command's exit status; its log:" >&2
    cat "$work/uml.log" >&2
  fi
  rm -rf "$work"
  return "$rc"
}

case "$runner" in
  native) run_native "$@" ;;
  uml) run_uml "$@" ;;
  auto) if native_can_works; then run_native "$@"; else run_uml "$@"; fi ;;
  *) echo "run_with_vcan: DFCOV_CAN_RUNNER must be native, uml or auto" >&2; exit 2 ;;
esac
