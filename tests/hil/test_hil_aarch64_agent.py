#!/usr/bin/env python3
"""Hardware-in-the-loop style: one robot of a process-mode run is the cross-built aarch64 dfagent.

dfsim (native) runs SCENARIO twice in process mode with ideal actuation (docs/processes.md):
  1. every robot a native dfagent;
  2. the same, except that robot TARGET_ID is the aarch64 dfagent under qemu-user
     (hil_agent.sh is dfsim's --agent program and chooses per robot).
The robot binary that would go onto a board thus talks DDS (the target's libddsc, the generated
types on the target ABI) with native agents and the simulator, step by step in lockstep.

Two cases, each a pair of runs:
  coverage (--scenario, robot --target-id emulated): run 2's final xi/xi0 and covered fraction
    within the tolerances process mode keeps against in-process (test_processes_ideal.cpp:
    0.05 and 0.10) of run 1's;
  connectivity (--connectivity-scenario, robot --connectivity-target-id emulated: consensus
    rounds, the ConnectivityState exchange paced by the world): in run 2 no round missed, as many
    states heard as in run 1, and every agent's lambda2 estimate within 1 % of the true lambda2
    (test_processes_connectivity.cpp's tolerance).
In both: the target program is an aarch64 ELF, the robot really ran under the emulator (the
wrapper's line in its log), no agent died, every agent finished as many steps as in run 1, and
in run 2 no agent rejected a mission or a sample as unreadable (not finite, bad parameters), had
a controller error or failed to publish.

Exit 77 (ctest: skipped, with the reason printed) when the native dfsim/dfagent are not built.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import time

XI_TOLERANCE = 0.05  # |xi/xi0 difference|, as test_processes_ideal (process mode vs in-process)
COVERED_TOLERANCE = 0.10  # |covered fraction difference|, likewise
LAMBDA2_RELATIVE_TOLERANCE = 0.01  # |estimate - truth| / truth, as test_processes_connectivity
EM_AARCH64 = 183


def elf_machine(path):
    with open(path, "rb") as f:
        header = f.read(20)
    if header[:4] != b"\x7fELF":
        return None
    return int.from_bytes(header[18:20], "little" if header[5] == 1 else "big")


def run_dfsim(args, scenario, out_dir, agent_program, env, domain):
    shutil.rmtree(out_dir, ignore_errors=True)
    os.makedirs(out_dir)
    command = [args.dfsim, "run", scenario, "--out", out_dir, "--mode", "processes", "--actuation", "ideal",
               "--quiet", "--agent", agent_program, "--step-timeout-s", str(args.step_timeout_s),
               "--join-timeout-s", str(args.join_timeout_s), "--domain-id", str(domain)]
    print("$", " ".join(command), flush=True)
    started = time.monotonic()
    with open(os.path.join(out_dir, "dfsim.log"), "w") as log:
        code = subprocess.call(command, stdout=log, stderr=subprocess.STDOUT, env=env)
    print(f"  exit {code} after {time.monotonic() - started:.1f} s", flush=True)
    if code != 0:
        with open(os.path.join(out_dir, "dfsim.log"), errors="replace") as log:
            sys.stdout.write(log.read())
        for name in sorted(os.listdir(os.path.join(out_dir, "agents"))):
            if name.endswith(".log"):
                with open(os.path.join(out_dir, "agents", name), errors="replace") as log:
                    print(f"--- {name}\n{log.read()[-3000:]}")
        raise SystemExit(f"dfsim failed ({code}) in {out_dir}")
    with open(os.path.join(out_dir, "summary.json")) as f:
        return json.load(f)


# Counters of an agent's end line (dfagent N end: key=value ...) that must stay 0.
WIRE_COUNTERS = ("missions_rejected", "controller_errors", "publish_failures", "not_finite", "bad_params")


def agent_counters(log_path):
    counters = {}
    with open(log_path, errors="replace") as f:
        for line in f:
            if " end: " in line and line.startswith("dfagent "):
                counters = {}
                for word in line.split():
                    key, sep, value = word.partition("=")
                    if sep:
                        try:
                            counters[key] = int(value, 0)
                        except ValueError:
                            pass
    return counters


def check(condition, message):
    if not condition:
        raise SystemExit("FAILED: " + message)


def run_pair(args, scenario, target_id, tag, domain):
    """Runs SCENARIO all-native and with robot TARGET_ID emulated (on DOMAIN and DOMAIN + 1);
    checks what both cases share."""
    env = dict(os.environ,
               DFCOV_HIL_TARGET_ID=str(target_id),
               DFCOV_HIL_TARGET_AGENT=os.path.abspath(args.target_agent),
               DFCOV_HIL_EMULATOR=args.emulator,
               DFCOV_HIL_NATIVE_AGENT=os.path.abspath(args.native_agent))
    native_dir = os.path.join(args.work, tag, "native")
    hil_dir = os.path.join(args.work, tag, "hil")
    native = run_dfsim(args, scenario, native_dir, os.path.abspath(args.native_agent), env, domain)
    hil = run_dfsim(args, scenario, hil_dir, os.path.abspath(args.wrapper), env, domain + 1)

    check(str(target_id) in hil["processes"]["agents"], f"{tag}: no agent {target_id} in the scenario")
    with open(os.path.join(hil_dir, "agents", f"agent_{target_id}.log"), errors="replace") as f:
        check(f"hil_agent: agent {target_id} runs" in f.read(),
              f"{tag}: agent {target_id} did not run under the emulator (no wrapper line in its log)")
    for name, summary in (("native", native), ("hil", hil)):
        check(summary["processes"]["actuation"] == "ideal", f"{tag} {name}: not ideal actuation")
        for agent_id, agent in summary["processes"]["agents"].items():
            check(not agent["dead"], f"{tag} {name}: agent {agent_id} died")
    for agent_id, agent in native["processes"]["agents"].items():
        emulated = hil["processes"]["agents"][agent_id]
        print(f"{tag} agent {agent_id}{' (emulated)' if agent_id == str(target_id) else ''}: steps "
              f"{agent['steps_done']} / {emulated['steps_done']}, rejected samples {agent['rejected_samples']} / "
              f"{emulated['rejected_samples']}, peak RSS {agent['peak_rss_kb']} / {emulated['peak_rss_kb']} kB "
              f"(native / hil)")
        check(agent["steps_done"] > 0 and emulated["steps_done"] == agent["steps_done"],
              f"{tag} agent {agent_id}: {emulated['steps_done']} steps with the emulated robot, "
              f"{agent['steps_done']} without")
        # A sample the agents could not read, or a mission the emulated robot refused, is what a
        # wire or ABI mismatch would show as. Samples of a neighbour whose descriptor has not yet
        # arrived (unknown_id) are a start-up race, natively too, and not counted here.
        counters = agent_counters(os.path.join(hil_dir, "agents", f"agent_{agent_id}.log"))
        for name in WIRE_COUNTERS:
            check(counters.get(name) == 0, f"{tag} agent {agent_id}: {name}={counters.get(name)} with the emulated robot")
    print(f"{tag}: wall {native['wall_time_s']:.1f} s / {hil['wall_time_s']:.1f} s, real-time factor "
          f"{native['real_time_factor']:.2f} / {hil['real_time_factor']:.2f} (native / hil)")
    return native, hil


def coverage_case(args):
    native, hil = run_pair(args, args.scenario, args.target_id, "coverage", args.domain_base)
    xi_native, xi_hil = native["final"]["xi_norm"], hil["final"]["xi_norm"]
    cov_native, cov_hil = native["final"]["covered_fraction"], hil["final"]["covered_fraction"]
    print(f"coverage: final xi/xi0 native {xi_native:.4f}, hil {xi_hil:.4f}; covered {cov_native:.4f} / {cov_hil:.4f}")
    check(abs(xi_native - xi_hil) <= XI_TOLERANCE, "coverage: xi/xi0 differs by more than the tolerance")
    check(abs(cov_native - cov_hil) <= COVERED_TOLERANCE, "coverage: covered fraction differs by more than the tolerance")


def connectivity_case(args):
    native, hil = run_pair(args, args.connectivity_scenario, args.connectivity_target_id, "connectivity",
                           args.domain_base + 2)
    truth = hil["connectivity"]["final_lambda2_true"]
    check(truth > 0.1 and not hil["connectivity"]["disconnected"], "connectivity: the graph is not connected")
    for agent_id, agent in hil["processes"]["agents"].items():
        c = agent["connectivity"]
        heard_native = native["processes"]["agents"][agent_id]["connectivity"]["states_heard"]
        print(f"connectivity agent {agent_id}: lambda2 estimate {c['lambda2_estimate']:.6f} (truth {truth:.6f}), "
              f"rounds missed {c['rounds_missed']}, states heard {c['states_heard']} (native {heard_native})")
        check(c["rounds_missed"] == 0, f"connectivity: agent {agent_id} missed rounds")
        check(c["states_heard"] == heard_native, f"connectivity: agent {agent_id} heard other states than natively")
        check(abs(c["lambda2_estimate"] - truth) <= LAMBDA2_RELATIVE_TOLERANCE * truth,
              f"connectivity: agent {agent_id}'s lambda2 estimate is off")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--dfsim", required=True)
    p.add_argument("--native-agent", required=True)
    p.add_argument("--target-agent", required=True)
    p.add_argument("--emulator", required=True, help="command line that runs a target program")
    p.add_argument("--wrapper", required=True)
    p.add_argument("--scenario", required=True)
    p.add_argument("--target-id", type=int, default=3)
    p.add_argument("--connectivity-scenario", required=True)
    p.add_argument("--connectivity-target-id", type=int, default=2)
    p.add_argument("--work", required=True)
    # Lockstep waits for every agent; the emulated one is slower, never skipped: a roomy limit
    # per step (dfsim's default is 2 s) so a busy machine cannot turn "slow" into "dead".
    p.add_argument("--step-timeout-s", type=float, default=30.0)
    p.add_argument("--join-timeout-s", type=float, default=120.0)
    # DDS domains of their own: dfsim's default (1 + pid % 99) and the DDS tests' (100 + pid % 100)
    # are shared by every run on the machine, and another run's agents on our domain show up as
    # rejected samples of unknown ids. Four per test: two cases, two runs each.
    p.add_argument("--domain-base", type=int, default=200 + 4 * (os.getpid() % 7))
    args = p.parse_args()

    for program in (args.dfsim, args.native_agent):
        if not os.access(program, os.X_OK):
            print(f"SKIP: no native {program}; build the host preset first (scripts/test.sh does)")
            return 77
    check(elf_machine(args.target_agent) == EM_AARCH64, f"{args.target_agent} is not an aarch64 ELF")
    check(elf_machine(args.native_agent) != EM_AARCH64, f"{args.native_agent} is not a native program")
    coverage_case(args)
    connectivity_case(args)
    print("PASSED")
    return 0


if __name__ == "__main__":
    sys.exit(main())
