#!/usr/bin/env bash
# The agent program of the hardware-in-the-loop style test (dfsim run --agent): dfsim starts it
# as `hil_agent.sh --config agents/agent_<id>.toml` for every robot. The robot whose agent_id is
# DFCOV_HIL_TARGET_ID runs the cross-built DFCOV_HIL_TARGET_AGENT under DFCOV_HIL_EMULATOR (a
# command line, split at spaces: qemu-aarch64-static -L /usr/aarch64-linux-gnu); every other
# robot runs the native DFCOV_HIL_NATIVE_AGENT. Both exec, so the process dfsim watches (and
# SIGKILLs when it calls the agent dead) is the agent itself, or qemu running it.
set -euo pipefail

args=("$@")
config=""
for ((i = 0; i < ${#args[@]}; ++i)); do
  if [ "${args[i]}" = --config ] && [ $((i + 1)) -lt ${#args[@]} ]; then config="${args[i + 1]}"; fi
done
if [ -z "$config" ] || [ ! -r "$config" ]; then
  echo "hil_agent: no readable --config in: $*" >&2
  exit 2
fi
: "${DFCOV_HIL_TARGET_ID:?}" "${DFCOV_HIL_TARGET_AGENT:?}" "${DFCOV_HIL_EMULATOR:?}" "${DFCOV_HIL_NATIVE_AGENT:?}"

id=$(sed -n 's/^[[:space:]]*agent_id[[:space:]]*=[[:space:]]*\([0-9][0-9]*\).*/\1/p' "$config" | head -n 1)
if [ "$id" != "$DFCOV_HIL_TARGET_ID" ]; then
  exec "$DFCOV_HIL_NATIVE_AGENT" "$@"
fi

# Locking memory under qemu-user would lock the emulator's reservation of the guest's whole
# address space, which fails or starves the machine: only "off" (dfagent's default) may run.
lock=$(sed -n 's/^[[:space:]]*lock_memory[[:space:]]*=[[:space:]]*"\([a-z]*\)".*/\1/p' "$config" | head -n 1)
if [ -n "$lock" ] && [ "$lock" != off ]; then
  echo "hil_agent: $config has lock_memory = \"$lock\"; under an emulator it must be \"off\"" >&2
  exit 2
fi
# The test reads this line from the agent's log: proof that this robot ran emulated.
echo "hil_agent: agent $id runs $DFCOV_HIL_TARGET_AGENT under $DFCOV_HIL_EMULATOR" >&2
read -r -a emulator <<<"$DFCOV_HIL_EMULATOR"
exec "${emulator[@]}" "$DFCOV_HIL_TARGET_AGENT" "$@"
