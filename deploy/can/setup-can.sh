#!/bin/sh
# Sets up a robot's drive bus by hand (or from a boot script), instead of systemd-networkd's
# deploy/can/80-can0.network. docs/deployment.md, "The CAN bus".
#   setup-can.sh [INTERFACE [BITRATE]]   as root: down, bit rate + restart-ms + queue, up
#   setup-can.sh --check [INTERFACE]     anyone: print the interface's bit rate, restart-ms, state
# Defaults: can0, 1000000 (every drive on the bus must use the same rate).
set -eu

# After bus-off the kernel restarts the controller only if the interface has a restart delay.
# The default, restart-ms 0, means never: the robot stays off its bus (its drives' watchdogs stop
# the wheels) until someone runs `ip link set can0 type can restart` by hand. 100 ms is short next
# to the drives' 0.25 s watchdog and long enough not to hammer a bus with a lasting fault
# (docs/motor-drives.md, "Bus-off recovery depends on the interface"; docs/faults.md).
RESTART_MS=100
# A short kernel transmit queue: dfagent keeps its own newest-wins queue for frames the kernel
# refuses (ENOBUFS), so that each axis gets its newest set-point, never a stale one, and an
# e-stop goes first. Frames already in the kernel's queue cannot be replaced, so keep it small:
# 10 frames are about 1.3 ms of bus time at 1 Mbit/s. (Some images raise it to 1000.)
TXQUEUELEN=10

check() {
  interface=$1
  if ! details=$(ip -details link show "$interface" 2>&1); then
    echo "setup-can.sh: $details" >&2
    return 1
  fi
  echo "$details"
  state=$(echo "$details" | sed -n 's/.*can state \([A-Z-]*\).*/\1/p')
  restart=$(echo "$details" | sed -n 's/.*restart-ms \([0-9]*\).*/\1/p')
  bitrate=$(echo "$details" | sed -n 's/.*bitrate \([0-9]*\).*/\1/p')
  qlen=$(echo "$details" | sed -n 's/.*qlen \([0-9]*\).*/\1/p')
  echo "$interface: bitrate=${bitrate:-?} restart-ms=${restart:-?} state=${state:-?} txqueuelen=${qlen:-?}"
  if [ -z "$restart" ]; then
    echo "$interface: no CAN controller settings (not a CAN interface; vcan has none)" >&2
    return 3
  fi
  if [ "$restart" = "0" ]; then
    echo "$interface: restart-ms is 0: a bus-off will never be recovered (run setup-can.sh as root)" >&2
    return 2
  fi
}

if [ "${1:-}" = "--check" ]; then
  check "${2:-can0}"
  exit
fi

interface=${1:-can0}
bitrate=${2:-1000000}
ip link set "$interface" down
ip link set "$interface" type can bitrate "$bitrate" restart-ms "$RESTART_MS"
ip link set "$interface" txqueuelen "$TXQUEUELEN"
ip link set "$interface" up
check "$interface"
