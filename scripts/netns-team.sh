#!/bin/sh
# Robots on separate hosts, on one machine: one network namespace per robot and one for the
# simulator, each with its own interface, joined by veth links to a bridge (docs/processes.md,
# "Robots on separate hosts"). DDS then runs over real UDP between hosts, with multicast
# discovery, and none of the loopback configuration's shortcuts.
#
#   scripts/netns-team.sh up PREFIX N     # namespaces PREFIXhub, PREFIXworld, PREFIX0 .. PREFIX<N-1>
#   scripts/netns-team.sh down PREFIX N   # removes them (also after a partial "up")
#
# In every namespace but the hub: lo, and dfnet0 on 10.213.0.0/24 (the world .254, robot i
# .<i+1>), a veth whose other end is a port of bridge br0 in PREFIXhub. The bridge floods
# multicast (no IGMP snooping: no querier runs). Needs root (CAP_NET_ADMIN, CAP_SYS_ADMIN).
# Traffic never leaves these namespaces: nothing is attached to the host's own interfaces.
set -eu

usage() {
  echo "usage: $0 up|down PREFIX N (N robots, 1..250)" >&2
  exit 2
}
[ $# -eq 3 ] || usage
action=$1
prefix=$2
count=$3
case $count in '' | *[!0-9]*) usage ;; esac
if [ "$count" -lt 1 ] || [ "$count" -gt 250 ]; then usage; fi

hub="${prefix}hub"

# join NAMESPACE PORT ADDRESS: a veth from NAMESPACE's dfnet0 to bridge port PORT in the hub.
join() {
  ip netns add "$1"
  ip -n "$1" link set lo up
  ip -n "$hub" link add "$2" type veth peer name dfnet0 netns "$1"
  ip -n "$hub" link set "$2" master br0 up
  ip -n "$1" address add "$3/24" dev dfnet0
  ip -n "$1" link set dfnet0 up multicast on
}

down() {
  for ns in "$hub" "${prefix}world" $(seq -f "${prefix}%g" 0 $((count - 1))); do
    if ip netns list | grep -qx "$ns\( (id: [0-9]*)\)\?"; then ip netns delete "$ns"; fi
  done
}

case $action in
  up)
    down
    ip netns add "$hub"
    ip -n "$hub" link add br0 type bridge mcast_snooping 0
    ip -n "$hub" link set br0 up
    join "${prefix}world" pw 10.213.0.254
    i=0
    while [ "$i" -lt "$count" ]; do
      join "${prefix}$i" "p$i" "10.213.0.$((i + 1))"
      i=$((i + 1))
    done
    ;;
  down) down ;;
  *) usage ;;
esac
